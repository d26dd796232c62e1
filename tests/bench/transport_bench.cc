// cfsnav-bench-transport: the DDS transport as the learner and the actors use it, on loopback
// with the project's Cyclone XML.
//  1. Ingest throughput: 1, 2 and 4 publisher processes (this binary re-executed) send
//     transition batches of the config's shape (num_uavs x steps_per_batch steps, frames of
//     camera.width x height) as fast as reliable writes go; one learner Ingest (take, check,
//     decode, replay) takes them. Transitions/s and MB/s in the steady part of the run, and the
//     batches lost (sent minus taken). Beside it, in the same invocation, `ddsperf` (Debian's
//     cyclonedds-tools) with the same number of publishers, the same sample size, the same XML
//     and reliable keep-all; the ratio is printed.
//  2. Policy broadcast latency: real cfsnav-actor processes (2 by default) for the quickstart and for the
//     paper network; versions published one at a time, each actor's publish-to-applied latency
//     (its status reports it: CRC check and load included, and the wait for its step loop).
//   build/bin/cfsnav-bench-transport [--config configs/quickstart.pbtxt]
//       [--paper-config configs/paper/train_playground.pbtxt] [--seconds 6] [--publishers 1,2,4]
//       [--versions 8] [--smoke] [--security]
//  3. With --security: ingest again with DDS Security on (deploy/make-certs.sh's PKI and
//     governance: samples encrypted), beside the figures without.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <thread>

#include "common/config/config_loader.h"
#include "common/dds/topics.h"
#include "common/dds/wire.h"
#include "common/policy/policy.h"
#include "common/util/flags.h"
#include "common/util/memory.h"
#include "learner/ingest/ingest.h"
#include "tests/support/processes.h"

namespace {

using namespace cfsnav;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A child that has not exited this long after it should have is killed: a hung publisher or
// actor ends the benchmark's case instead of the benchmark.
constexpr std::chrono::seconds kChildLimit{120};

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// One steady-state batch of the config's shape, with storage for what its spans point to.
struct BatchBuilder {
  explicit BatchBuilder(const config::Config& c, uint32_t actor_id) : uavs(c.env().num_uavs()) {
    const int n = c.env().num_uavs() * c.actor().steps_per_batch();
    const std::size_t frame_bytes = obs::ObservationSpec::FromConfig(c.camera()).FrameBytes();
    std::mt19937 rng(actor_id);
    frame.resize(frame_bytes);
    for (uint8_t& b : frame) b = static_cast<uint8_t>(rng());
    steps.assign(n, dds::UavStepMsg{});
    for (int i = 0; i < n; ++i) {
      dds::UavStepMsg& s = steps[i];
      s.uav = static_cast<uint32_t>(i % c.env().num_uavs());
      s.action = {0.1f, -0.2f, 0.3f};
      s.next_vec = {1, 2, 3, 0.5f, 0, 0};
      s.next_frame = frame;
    }
    batch.actor_id = actor_id;
    const obs::ObservationSpec o = obs::ObservationSpec::FromConfig(c.camera());
    batch.height = static_cast<uint16_t>(o.height);
    batch.width = static_cast<uint16_t>(o.width);
    batch.depth_bits = static_cast<uint8_t>(o.depth_bits);
    batch.steps = steps;
  }
  // The first batch opens every UAV's episode (so that ingest puts every step into replay).
  void OpenEpisodes(bool open) {
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const bool first = open && i < static_cast<std::size_t>(uavs);
      steps[i].episode_start = first;
      steps[i].first_frame = first ? std::span<const uint8_t>(frame) : std::span<const uint8_t>();
    }
  }
  // Serialized size, near enough: frames plus the fixed fields and sequence lengths.
  std::size_t WireBytes() const {
    std::size_t bytes = 48;
    for (const dds::UavStepMsg& s : steps) bytes += s.next_frame.size() + s.first_frame.size() + 80;
    return bytes;
  }

  int uavs;
  std::vector<uint8_t> frame;
  std::vector<dds::UavStepMsg> steps;
  dds::TransitionBatchMsg batch;
};

// Child mode: once matched, publish for `seconds`; writes "sent failed" to `result` (failed:
// writes held back past transport.max_blocking_time_ms, then retried with the same seq as an
// actor retries them; a seq gap would end the stream's episode at the learner).
int Publish(const config::Config& c, uint32_t actor_id, double seconds, const fs::path& result) {
  auto connection = dds::Connection::Open(c.transport(), dds::ActorPartition(actor_id));
  if (!connection.ok()) return std::fprintf(stderr, "%s\n", connection.status().message().c_str()), 3;
  auto out = dds::Publisher<dds::TransitionBatchMsg>::Create(connection->get(), actor_id);
  if (!out.ok()) return std::fprintf(stderr, "%s\n", out.status().message().c_str()), 3;
  const auto deadline = Clock::now() + 30s;
  while (Clock::now() < deadline) {
    auto m = (*out)->Matched();
    if (m.ok() && *m > 0) break;
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(1s);  // both sides discovered: a volatile reader misses earlier samples
  BatchBuilder b(c, actor_id);
  uint64_t sent = 0, failed = 0;
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (Clock::now() < end) {
    b.OpenEpisodes(sent == 0);
    b.batch.seq = sent;  // as an actor does, a batch held back is sent again, not skipped
    if ((*out)->Write(b.batch).ok()) {
      ++sent;
    } else {
      ++failed;  // held back past transport.max_blocking_time_ms
    }
  }
  std::ofstream(result) << sent << " " << failed << "\n";
  std::fflush(nullptr);
  std::_Exit(0);  // as the learner does: no Cyclone teardown
}

void Secure(const std::string& certs, config::Config* c) {
  if (certs.empty()) return;
  c->mutable_transport()->mutable_security()->set_enabled(true);
  c->mutable_transport()->mutable_security()->set_certs_dir(certs);
}

struct IngestPoint {
  double steps_per_s = 0, mb_per_s = 0;
  uint64_t sent = 0, taken = 0, failed_writes = 0;
};

// `admit`: through the learner's Ingest; otherwise only taken from DDS (where the time goes).
// `certs`: with DDS Security, the PKI of deploy/make-certs.sh there (empty: without).
IngestPoint MeasureIngest(const config::Config& base, const fs::path& config_path, int publishers, double seconds,
                          bool admit, const std::string& certs, const fs::path& tmp) {
  config::Config c = base;
  const int domain = (certs.empty() ? (admit ? 100 : 120) : 140) + publishers;
  c.mutable_transport()->set_domain_id(domain);
  Secure(certs, &c);
  std::vector<pid_t> children;
  for (int k = 0; k < publishers; ++k) {
    children.push_back(testing::Spawn("cfsnav-bench-transport",
                                      {"--config", config_path.string(), "--publish-as", std::to_string(k), "--domain",
                                       std::to_string(domain), "--seconds", std::to_string(seconds), "--result",
                                       (tmp / ("sent." + std::to_string(k))).string(), "--security-certs", certs},
                                      tmp / ("publisher." + std::to_string(k) + ".log")));
  }
  auto connection = dds::Connection::Open(c.transport(), "learner");
  auto input = dds::Subscriber<dds::TransitionBatchMsg>::Create(connection->get());
  const obs::ObservationSpec observation = obs::ObservationSpec::FromConfig(c.camera());
  learner::replay::ReplayBuffer replay({.capacity = c.replay().capacity(), .observation = observation});
  // Never holding inserts back: below min_size_to_sample every insert proceeds.
  learner::replay::RateLimiter limiter(
      {.samples_per_insert = 1, .min_size_to_sample = int64_t{1} << 60, .error_buffer = 0});
  BatchBuilder shape(c, 0);
  learner::ingest::Ingest ingest(input->get(), &replay, &limiter,
                                 {observation, static_cast<uint32_t>(shape.steps.size()),
                                  static_cast<uint32_t>(c.env().num_uavs()), obs::TransitionBounds::FromConfig(c)});
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> raw_batches{0}, raw_steps{0};
  std::thread taker([&] {
    while (!stop) {
      if (admit) {
        (void)ingest.PollOnce(50ms, stop);
      } else {
        (void)(*input)->Take(50ms, 16, [&](const dds::TransitionBatchMsg& b) {
          raw_steps += b.steps.size();
          ++raw_batches;
        });
      }
    }
  });
  const auto taken = [&] {
    if (!admit) return std::pair<uint64_t, uint64_t>(raw_batches, raw_steps);
    const learner::ingest::IngestCounters k = ingest.counters();
    uint64_t n = k.batches;
    for (uint64_t r : k.refused) n += r;
    return std::pair<uint64_t, uint64_t>(n, k.steps);
  };
  IngestPoint p;
  const auto give_up = Clock::now() + 40s;
  while (taken().first == 0 && Clock::now() < give_up) std::this_thread::sleep_for(5ms);
  // The steady part: publishers start within a few hundred ms of each other.
  std::this_thread::sleep_for(std::chrono::duration<double>(std::min(1.0, seconds / 4)));
  const auto a = taken();
  const auto ta = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds - 2 * std::min(1.0, seconds / 4)));
  const auto b = taken();
  const double dt = Seconds(Clock::now() - ta);
  p.steps_per_s = static_cast<double>(b.second - a.second) / dt;
  p.mb_per_s = static_cast<double>(b.first - a.first) * static_cast<double>(shape.WireBytes()) / dt / 1e6;
  for (pid_t child : children) testing::WaitExit(child, kChildLimit);
  for (auto last = taken();;) {  // drain
    std::this_thread::sleep_for(500ms);
    const auto now = taken();
    if (now == last) break;
    last = now;
  }
  p.taken = taken().first;
  for (int k = 0; k < publishers; ++k) {
    uint64_t sent = 0, failed = 0;
    std::ifstream(tmp / ("sent." + std::to_string(k))) >> sent >> failed;
    p.sent += sent;
    p.failed_writes += failed;
  }
  stop = true;
  limiter.Close();
  taker.join();
  return p;
}

// ddsperf with `publishers` pub processes and one sub: the sub's per-second MB/s, median of the
// seconds where all publishers ran.
struct DdsperfPoint {
  double mb_per_s = 0;
  uint64_t lost = 0;
  bool ran = false;
};

DdsperfPoint MeasureDdsperf(const std::string& xml, int publishers, std::size_t bytes, double seconds,
                            const fs::path& tmp) {
  const fs::path xml_file = tmp / "cyclonedds.xml";
  std::ofstream(xml_file) << xml;
  const std::map<std::string, std::string> env{{"CYCLONEDDS_URI", "file://" + xml_file.string()}};
  const std::string domain = std::to_string(150 + publishers), size = std::to_string(bytes);
  const std::string run_for = std::to_string(static_cast<int>(seconds + 0.5));
  const fs::path sub_log = tmp / "ddsperf.sub.log";
  const std::string sub_for = std::to_string(static_cast<int>(seconds + 3.5));
  const pid_t sub = testing::SpawnCommand({"ddsperf", "-k", "all", "-i", domain, "-D", sub_for, "sub"}, sub_log, env);
  std::this_thread::sleep_for(500ms);
  std::vector<pid_t> pubs;
  for (int k = 0; k < publishers; ++k) {
    pubs.push_back(testing::SpawnCommand({"ddsperf", "-k", "all", "-i", domain, "-D", run_for, "pub", "size", size},
                                         tmp / ("ddsperf.pub." + std::to_string(k) + ".log"), env));
  }
  const auto limit = kChildLimit + std::chrono::seconds(static_cast<int64_t>(seconds) + 4);
  for (pid_t p : pubs) testing::WaitExit(p, limit);
  DdsperfPoint out;
  out.ran = testing::WaitExit(sub, limit) == 0;
  std::ifstream in(sub_log);
  const std::regex line(R"(lost (\d+) delta \d+ lost \d+ rate [0-9.]+ kS/s ([0-9.]+) Mb/s)");
  std::vector<double> rates;
  std::string l;
  while (std::getline(in, l)) {
    std::smatch m;
    if (!std::regex_search(l, m, line)) continue;
    out.lost = std::stoull(m[1]);
    rates.push_back(std::stod(m[2]) / 8.0);
  }
  // Drop the first and last seconds (start-up, wind-down).
  if (rates.size() > 2) rates = std::vector<double>(rates.begin() + 1, rates.end() - 1);
  out.mb_per_s = Median(rates);
  out.ran = out.ran && !rates.empty();
  return out;
}

// The first versions a process receives are slow (Cyclone's and the allocator's buffers
// growing: 100-200 ms for 13 MB here); a learner broadcasts for hours, so they are not counted.
constexpr int kWarmUpVersions = 2;

struct LatencyPoint {
  std::map<uint32_t, std::vector<double>> ms;    // per actor, one per version applied
  std::map<uint32_t, double> swarm_steps_per_s;  // per actor, at the end
  int versions = 0;
  std::size_t floats = 0;
};

LatencyPoint MeasureLatency(const fs::path& config_path, int domain, int actor_count, int versions,
                            const fs::path& tmp) {
  LatencyPoint out;
  auto cfg = LoadConfigFile(config_path.string());
  if (!cfg.ok()) return out;
  cfg->mutable_transport()->set_domain_id(domain);
  std::vector<pid_t> actors;
  for (int k = 0; k < actor_count; ++k) {
    actors.push_back(testing::Spawn(
        "cfsnav-actor",
        {"--config", config_path.string(), "--actor-id", std::to_string(k), "--set",
         "transport.domain_id=" + std::to_string(domain), "--set", "actor.status_period_s=0.05", "--log-level", "warn"},
        tmp / ("actor." + std::to_string(k) + ".log")));
  }
  auto connection = dds::Connection::Open(cfg->transport(), "learner");
  auto writer = dds::Publisher<dds::PolicyMsg>::Create(connection->get());
  auto statuses = dds::Subscriber<dds::ActorStatusMsg>::Create(connection->get());
  policy::Policy policy(policy::PolicySpecFromConfig(*cfg));
  policy.Init(cfg->seed());
  std::vector<float> flat;
  nn::FlattenValues(policy.Parameters(), &flat);
  out.floats = flat.size();
  std::map<uint32_t, dds::ActorStatusMsg> last;
  const auto poll = [&] {
    (void)(*statuses)->Take(20ms, 16, [&](const dds::ActorStatusMsg& s) { last[s.actor_id] = s; });
  };
  const auto until = [&](const std::function<bool()>& ok, std::chrono::seconds limit) {
    const auto end = Clock::now() + limit;
    while (!ok() && Clock::now() < end) poll();
    return ok();
  };
  if (until([&] { return static_cast<int>(last.size()) == actor_count; }, 60s)) {
    const dds::LearnerIncarnation incarnation = dds::LearnerIncarnation::Draw();
    for (int v = 1; v <= versions; ++v) {
      if (!(*writer)->Write(dds::PackPolicy(incarnation, static_cast<uint64_t>(v), 0, policy.fingerprint(), flat)).ok())
        break;
      const bool applied = until(
          [&] {
            return std::all_of(last.begin(), last.end(),
                               [&](const auto& kv) { return kv.second.policy_version == static_cast<uint64_t>(v); });
          },
          10s);
      if (!applied) break;
      if (v > kWarmUpVersions) {
        for (const auto& [id, s] : last) out.ms[id].push_back(s.policy_latency_ms);
      }
      out.versions = v;
      std::this_thread::sleep_for(200ms);
    }
    for (const auto& [id, s] : last) out.swarm_steps_per_s[id] = s.steps_per_second / cfg->env().num_uavs();
  }
  for (pid_t a : actors) ::kill(a, SIGTERM);
  for (pid_t a : actors) testing::WaitExit(a, kChildLimit);
  return out;
}

// What the tables share: the batch shape, the measuring time, and where the processes' logs go.
struct Run {
  config::Config cfg;
  std::string config_path;
  double seconds = 6;
  fs::path tmp;
};

// Ingest against ddsperf for each publisher count; `mb_per_s` receives ingest's MB/s. Whether
// the target (>= 0.8 x ddsperf, zero loss) was met.
bool IngestTable(const Run& r, const std::vector<int64_t>& counts, std::vector<double>* mb_per_s) {
  const std::string xml = dds::TransportXml(r.cfg.transport());
  const std::size_t bytes = BatchBuilder(r.cfg, 0).WireBytes();
  std::printf("transition batches of %s: %d steps (%d UAVs x %d), %dx%d frames, %.1f kB on the wire; %g s per point\n",
              r.config_path.c_str(), r.cfg.env().num_uavs() * r.cfg.actor().steps_per_batch(), r.cfg.env().num_uavs(),
              r.cfg.actor().steps_per_batch(), r.cfg.camera().width(), r.cfg.camera().height(), bytes / 1e3, r.seconds);
  std::printf("%-11s %13s %9s %12s %7s | %12s | %12s %6s | %6s\n", "publishers", "transitions/s", "MB/s",
              "batches sent", "lost", "take-only", "ddsperf MB/s", "lost", "ratio");
  bool met = true;
  for (const int64_t count : counts) {
    const int n = static_cast<int>(count);  // in [1, 16] (--publishers)
    const IngestPoint p = MeasureIngest(r.cfg, r.config_path, n, r.seconds, true, "", r.tmp);
    const IngestPoint raw = MeasureIngest(r.cfg, r.config_path, n, r.seconds, false, "", r.tmp);
    mb_per_s->push_back(p.mb_per_s);
    const DdsperfPoint d = MeasureDdsperf(xml, n, bytes, r.seconds, r.tmp);
    const uint64_t lost = p.sent - std::min(p.sent, p.taken);
    const double ratio = d.mb_per_s > 0 ? p.mb_per_s / d.mb_per_s : 0;
    std::printf("%-11d %13.0f %9.1f %12llu %7llu | %12.1f | %12.1f %6llu | %5.2fx%s\n", n, p.steps_per_s, p.mb_per_s,
                static_cast<unsigned long long>(p.sent), static_cast<unsigned long long>(lost), raw.mb_per_s,
                d.mb_per_s, static_cast<unsigned long long>(d.lost), ratio, d.ran ? "" : "  (ddsperf did not run)");
    if (p.failed_writes > 0)
      std::printf("            %llu writes timed out (held back past max_blocking_time)\n",
                  static_cast<unsigned long long>(p.failed_writes));
    met = met && lost == 0 && ratio >= 0.8;
  }
  std::printf("target (ingest >= 0.80 x ddsperf MB/s, zero loss): %s\n\n", met ? "met" : "NOT met");
  return met;
}

// The cost of DDS Security as deploy/make-certs.sh's governance sets it up: every sample
// encrypted (AES-GCM), submessages signed, discovery and liveliness encrypted.
Status SecurityTable(const Run& r, const std::vector<int64_t>& counts, const std::vector<double>& plain_mb_per_s) {
  const fs::path certs = r.tmp / "certs";
  const std::string make =
      "deploy/make-certs.sh --out " + certs.string() + " --actors 16 > " + (r.tmp / "certs.log").string() + " 2>&1";
  if (std::system(make.c_str()) != 0) return Internal("deploy/make-certs.sh failed: " + (r.tmp / "certs.log").string());
  std::printf("%-11s %13s %9s %7s | %12s | %6s\n", "publishers", "transitions/s", "MB/s", "lost", "no security",
              "ratio");
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const int n = static_cast<int>(counts[i]);
    const IngestPoint p = MeasureIngest(r.cfg, r.config_path, n, r.seconds, true, certs.string(), r.tmp);
    std::printf("%-11d %13.0f %9.1f %7llu | %12.1f | %5.2fx  (DDS Security)\n", n, p.steps_per_s, p.mb_per_s,
                static_cast<unsigned long long>(p.sent - std::min(p.sent, p.taken)), plain_mb_per_s[i],
                plain_mb_per_s[i] > 0 ? p.mb_per_s / plain_mb_per_s[i] : 0);
  }
  std::printf("\n");
  return Status::Ok();
}

// Publish-to-applied latency of policy broadcasts, for each config. Whether every actor applied
// each version within 100 ms.
bool LatencyTable(const std::vector<std::string>& configs, int actors, int versions, const fs::path& tmp) {
  std::printf("%-34s %10s %6s %11s %11s %14s\n", "policy broadcast", "floats", "actor", "median ms", "max ms",
              "swarm steps/s");
  bool within = true;
  int domain_for = 180;
  for (const std::string& path : configs) {
    const LatencyPoint l = MeasureLatency(path, domain_for++, actors, versions, tmp);
    if (l.versions < versions) {
      std::printf("%-34s only %d of %d versions applied by every actor (logs in %s)\n", path.c_str(), l.versions,
                  versions, tmp.c_str());
      within = false;
      continue;
    }
    for (const auto& [id, ms] : l.ms) {
      const double worst = *std::max_element(ms.begin(), ms.end());
      std::printf("%-34s %10zu %6u %11.1f %11.1f %14.1f\n", path.c_str(), l.floats, id, Median(ms), worst,
                  l.swarm_steps_per_s.at(id));
      within = within && worst <= 100;
    }
  }
  std::printf("target (every actor applies each version within 100 ms): %s\n", within ? "met" : "NOT met");
  return within;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = "configs/quickstart.pbtxt", paper_path = "configs/paper/train_playground.pbtxt";
  std::string result, security_certs;
  std::vector<int64_t> publisher_counts = {1, 2, 4};
  double seconds = 6;
  int64_t versions = 10, latency_actors = 2, domain = 0;
  std::optional<int64_t> publish_as;
  bool smoke = false, security = false;
  FlagParser flags("cfsnav-bench-transport", "Ingest throughput beside ddsperf, and policy broadcast latency.");
  flags.AddString("config", &config_path, "batch shape and transport (default configs/quickstart.pbtxt)");
  flags.AddString("paper-config", &paper_path, "the paper network, for the latency part");
  flags.AddIntList("publishers", &publisher_counts, {1, 16}, "publisher process counts (default 1,2,4)");
  flags.AddDouble("seconds", &seconds, {3, 3600}, "publishing time per point (default 6)");
  flags.AddInt("versions", &versions, {kWarmUpVersions + 1, 100000},
               "policy versions per latency run, the first 2 not counted (default 10)");
  flags.AddInt("latency-actors", &latency_actors, {1, 64}, "cfsnav-actor processes in the latency part (default 2)");
  flags.AddBool("smoke", &smoke, "1 publisher, 3 s, 4 versions (the CTest bench entry)");
  flags.AddBool("security", &security, "also measure ingest with DDS Security on (a PKI by deploy/make-certs.sh)");
  flags.AddString("security-certs", &security_certs, "internal: the publisher's PKI (empty: no security)");
  flags.AddInt("publish-as", &publish_as, {0, 1024}, "internal: run as publisher number N");
  flags.AddInt("domain", &domain, {0, 230}, "internal: the publisher's domain");
  flags.AddString("result", &result, "internal: where the publisher writes its counts");
  if (Status s = flags.Parse(argc, argv); !s.ok() || flags.help_requested()) {
    std::fprintf(s.ok() ? stdout : stderr, "%s\n", s.ok() ? flags.Usage().c_str() : s.message().c_str());
    return s.ok() ? 0 : 2;
  }
  auto cfg = LoadConfigFile(config_path);
  if (!cfg.ok()) return std::fprintf(stderr, "%s\n", cfg.status().message().c_str()), 2;
  KeepFreedMemory();  // as every cfsnav process does (common/util/memory.h)
  if (publish_as) {
    cfg->mutable_transport()->set_domain_id(static_cast<int>(domain));
    Secure(security_certs, &*cfg);
    return Publish(*cfg, static_cast<uint32_t>(*publish_as), seconds, result);
  }
  if (smoke) seconds = 3, versions = 4, publisher_counts = {1};
  const Run run{*cfg, config_path, seconds,
                fs::temp_directory_path() / ("cfsnav_bench_transport_" + std::to_string(::getpid()))};
  fs::create_directories(run.tmp);
  std::vector<double> plain_mb_per_s;
  const bool met = IngestTable(run, publisher_counts, &plain_mb_per_s);
  if (security) {
    if (Status s = SecurityTable(run, publisher_counts, plain_mb_per_s); !s.ok())
      return std::fprintf(stderr, "%s\n", s.message().c_str()), 1;
  }
  const bool within =
      LatencyTable({config_path, paper_path}, static_cast<int>(latency_actors), static_cast<int>(versions), run.tmp);
  if (within && met) fs::remove_all(run.tmp);  // else kept: the processes' logs
  return 0;
}
