// cfsnav-bench-load: one real cfsnav-learner (its config's network, replay persisted, the
// dashboard on) under N synthetic publisher processes (cfsnav-bench-transport's, sending the
// config's batch shape as fast as reliable writes go) for --minutes per N. Every 5 s it samples
// the learner's RSS, the time /metrics and /api/status take to answer, and the learner's metrics
// line. Per N it prints (and writes to --out as markdown, with the RSS series as CSV):
//   ingest: accepted UAV steps/s and MB/s over the steady part; the rate limiter keeps it at
//     what training consumes (samples_per_insert), so the rest is backpressure;
//   backpressure: batches sent, writes that stayed blocked past transport.max_blocking_time_ms
//     (retried), and accepted batches against offered ones;
//   RSS: at the first sample, the largest, the last, and the growth from when replay is full
//     (bounded means no growth then);
//   refusals (must be 0) and the dashboard's and /metrics' median and largest answer times.
// It fails (exit 1) on a refusal, a failed answer, or RSS growth over the second half past
// --max-rss-growth-mb.
//   build/bin/cfsnav-bench-load [--config configs/quickstart.pbtxt] [--publishers 8,16,32]
//       [--minutes 10] [--out runs/load] [--max-rss-growth-mb 64] [--replay-capacity N]
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/config/config_loader.h"
#include "common/metrics/metrics_record.h"
#include "common/obs/observation_spec.h"
#include "common/util/flags.h"
#include "tests/support/processes.h"

// Last: before Eigen's headers, it breaks their compilation (g++ 12).
#include <httplib.h>

namespace {

using namespace cfsnav;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double RssMb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return -1;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// Milliseconds a GET takes, -1 when it fails.
double TimedGet(int port, const std::string& path) {
  httplib::Client client("127.0.0.1", port);
  client.set_connection_timeout(10);
  client.set_read_timeout(10);
  const auto t = Clock::now();
  auto res = client.Get(path);
  return res && res->status == 200 ? testing::SecondsSince(t) * 1000 : -1;
}

struct Point {
  int publishers = 0;
  double steps_per_s = 0, mb_per_s = 0;
  uint64_t sent = 0, blocked = 0, accepted_batches = 0;
  double refused = 0;
  double rss_first = 0, rss_max = 0, rss_last = 0;
  // Growth from the first sample with replay full to the last; -1 when replay never filled
  // (two samples at least).
  double rss_growth_full = -1;
  double metrics_ms_median = 0, metrics_ms_max = 0, status_ms_median = 0, status_ms_max = 0;
  int failed_gets = 0;
};

Point Measure(const fs::path& config, const config::Config& c, int publishers, double minutes, int64_t capacity,
              const fs::path& out) {
  Point p;
  p.publishers = publishers;
  const fs::path dir = out / ("n" + std::to_string(publishers));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int domain = 150 + publishers % 50, port = 19000 + publishers;
  const std::vector<std::string> shared = {"--config", config.string(), "--set",
                                           "transport.domain_id=" + std::to_string(domain)};
  std::vector<std::string> args = shared;
  for (const std::string& a : {std::string("--run-dir"), (dir / "run").string(), std::string("--set"),
                               "dashboard.port=" + std::to_string(port), std::string("--set"),
                               "replay.capacity=" + std::to_string(capacity)}) {
    args.push_back(a);
  }
  const pid_t learner = testing::Spawn("cfsnav-learner", args, dir / "learner.log");
  if (!testing::WaitFor([&] { return testing::ReadFile(dir / "learner.log").find("learner on") != std::string::npos; },
                        60s)) {
    std::cerr << "the learner did not start:\n" << testing::ReadFile(dir / "learner.log");
    std::exit(1);
  }
  const double seconds = minutes * 60;
  std::vector<pid_t> children;
  for (int k = 0; k < publishers; ++k) {
    children.push_back(testing::Spawn(
        "cfsnav-bench-transport",
        {"--config", config.string(), "--publish-as", std::to_string(k), "--domain", std::to_string(domain),
         "--seconds", std::to_string(seconds), "--result", (dir / ("sent." + std::to_string(k))).string()},
        dir / ("publisher." + std::to_string(k) + ".log")));
  }
  const fs::path metrics = dir / "run" / "metrics.jsonl";
  std::ofstream rss_csv(dir / "rss.csv");
  rss_csv << "seconds,rss_mb,env_steps,replay_size\n";
  std::vector<double> metrics_ms, status_ms;
  std::vector<std::pair<double, double>> rss;  // (seconds, MB)
  std::optional<std::size_t> full_from;        // the first sample of rss with replay full
  const auto started = Clock::now();
  double steps_a = -1, t_a = 0, steps_b = 0, t_b = 0;
  const double warm = std::min(60.0, seconds / 5);
  while (testing::SecondsSince(started) < seconds + 2) {
    std::this_thread::sleep_for(5s);
    const double t = testing::SecondsSince(started), mb = RssMb(learner);
    const double m = TimedGet(port, "/metrics"), s = TimedGet(port, "/api/status");
    (m < 0 ? p.failed_gets++ : (metrics_ms.push_back(m), 0));
    (s < 0 ? p.failed_gets++ : (status_ms.push_back(s), 0));
    const std::string line = testing::LastLine(metrics);
    const double steps = testing::Field(line, "env_steps");
    rss.emplace_back(t, mb);
    const double replay_size = testing::Field(line, "replay_size");
    if (!full_from && replay_size >= capacity) full_from = rss.size() - 1;
    rss_csv << t << "," << mb << "," << steps << "," << replay_size << "\n";
    if (t >= warm && steps_a < 0 && steps >= 0) steps_a = steps, t_a = t;
    if (t <= seconds && steps >= 0) steps_b = steps, t_b = t;
    std::printf("  N=%d %5.0f s: RSS %.0f MB, env steps %.0f, /metrics %.1f ms, /api/status %.1f ms\n", publishers, t,
                mb, steps, m, s);
    std::fflush(stdout);
  }
  for (pid_t child : children) testing::WaitExit(child, 120s);
  for (int k = 0; k < publishers; ++k) {
    std::ifstream in(dir / ("sent." + std::to_string(k)));
    uint64_t sent = 0, failed = 0;
    in >> sent >> failed;
    p.sent += sent;
    p.blocked += failed;
  }
  const std::string last = testing::LastLine(metrics);
  p.refused = testing::Field(last, "refused");
  ::kill(learner, SIGTERM);
  testing::WaitExit(learner, 120s);
  const obs::ObservationSpec o = obs::ObservationSpec::FromConfig(c.camera());
  const int steps_per_batch = c.env().num_uavs() * c.actor().steps_per_batch();
  if (t_b > t_a && steps_a >= 0) {
    p.steps_per_s = (steps_b - steps_a) / (t_b - t_a);
    p.mb_per_s = p.steps_per_s * static_cast<double>(o.FrameBytes()) / 1e6;
  }
  p.accepted_batches = static_cast<uint64_t>(std::max(0.0, testing::Field(last, "env_steps")) / steps_per_batch);
  p.rss_first = rss.empty() ? 0 : rss.front().second;
  for (const auto& [t, mb] : rss) p.rss_max = std::max(p.rss_max, mb);
  p.rss_last = rss.empty() ? 0 : rss.back().second;
  if (full_from && *full_from + 1 < rss.size()) p.rss_growth_full = rss.back().second - rss[*full_from].second;
  p.metrics_ms_median = Percentile(metrics_ms, 0.5);
  p.metrics_ms_max = Percentile(metrics_ms, 1.0);
  p.status_ms_median = Percentile(status_ms, 0.5);
  p.status_ms_max = Percentile(status_ms, 1.0);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = "configs/quickstart.pbtxt", out_dir = "runs/load";
  std::vector<int64_t> counts = {8, 16, 32};
  double minutes = 10, max_rss_growth_mb = 64;
  int64_t capacity = 0;
  FlagParser flags("cfsnav-bench-load", "N synthetic publishers into one learner: ingest, backpressure, RSS, answers.");
  flags.AddString("config", &config_path,
                  "the learner's config and the batch shape (default configs/quickstart.pbtxt)");
  flags.AddIntList("publishers", &counts, {1, 256}, "publisher process counts (default 8,16,32)");
  flags.AddDouble("minutes", &minutes, {0.5, 600}, "publishing time per count (default 10)");
  flags.AddString("out", &out_dir, "where the report and the RSS series go (default runs/load)");
  flags.AddDouble("max-rss-growth-mb", &max_rss_growth_mb, {0, 1e6},
                  "fail when the learner's RSS grows by more once its replay is full, when nothing should "
                  "grow (default 64)");
  flags.AddInt("replay-capacity", &capacity, {0, int64_t{1} << 40},
               "the learner's replay.capacity (default 0: the config's); small, replay fills and RSS growth "
               "is checked in a short run");
  if (const Status s = flags.Parse(argc, argv); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 2;
  }
  auto c = LoadConfigFile(config_path);
  if (!c.ok()) {
    std::fprintf(stderr, "%s\n", c.status().message().c_str());
    return 2;
  }
  const fs::path out = fs::absolute(out_dir);
  if (capacity == 0) capacity = c->replay().capacity();
  std::vector<Point> points;
  for (const int64_t count : counts) {
    const int n = static_cast<int>(count);  // in [1, 256] (--publishers)
    std::printf("N = %d publishers for %.1f min\n", n, minutes);
    points.push_back(Measure(fs::absolute(config_path), *c, n, minutes, capacity, out));
  }
  std::ostringstream r;
  r << std::fixed << std::setprecision(1) << "Load test: cfsnav-bench-load --config " << config_path << " --minutes "
    << minutes << " (batches of " << c->env().num_uavs() * c->actor().steps_per_batch() << " steps, "
    << c->camera().width() << "x" << c->camera().height() << " frames)\n\n"
    << "| publishers | accepted steps/s | MB/s | batches sent | writes blocked > max_blocking_time | refused | "
       "RSS first / max / last (MB) | RSS growth, replay full (MB) | /metrics median / max (ms) | /api/status median / "
       "max (ms) | failed answers |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Point& p : points) {
    r << "| " << p.publishers << " | " << p.steps_per_s << " | " << p.mb_per_s << " | " << p.sent << " | " << p.blocked
      << " | " << p.refused << " | " << p.rss_first << " / " << p.rss_max << " / " << p.rss_last << " | "
      << (p.rss_growth_full < 0 ? std::string("replay never full") : std::to_string(p.rss_growth_full)) << " | "
      << p.metrics_ms_median << " / " << p.metrics_ms_max << " | " << p.status_ms_median << " / " << p.status_ms_max
      << " | " << p.failed_gets << " |\n";
  }
  std::cout << "\n" << r.str();
  std::ofstream(out / "report.md") << r.str();
  bool ok = true;
  for (const Point& p : points) {
    if (p.refused != 0 || p.failed_gets != 0) ok = false;
    if (p.rss_growth_full > max_rss_growth_mb) {
      std::printf(
          "FAILED: N=%d: the learner's RSS grew %.1f MB with its replay full (bound %.1f MB, "
          "--max-rss-growth-mb)\n",
          p.publishers, p.rss_growth_full, max_rss_growth_mb);
      ok = false;
    } else if (p.rss_growth_full < 0) {
      std::printf("N=%d: replay never filled, so RSS growth was not bounded (a smaller --replay-capacity fills it)\n",
                  p.publishers);
    }
  }
  return ok ? 0 : 1;
}
