// The chaos soak (label chaos; not in the default CI run): a local cluster (cfsnav-launch, a
// learner and actors, real DDS on loopback) trains for --minutes while faults hit it at random,
// seeded by --seed:
//   actor_kill     kill -9 of a random actor (the launcher restarts it)
//   actor_stop     SIGSTOP of a random actor for 8-15 s, then SIGCONT
//   learner_kill   kill -9 of the learner (the launcher restarts it; it restores its replay)
//   launcher_kill  kill -9 of the launcher (its children stop with it); the soak starts a new one
//   disk_full      the run directory's file system filled for 20 s: a size-limited tmpfs
//                  (ENOSPC), or where none can be mounted, RLIMIT_FSIZE on the learner (EFBIG)
//   rogue          a publisher of bad transition batches for 20 s
// Every kind runs at least once (the first rounds take them in a seeded order). Throughout, the
// invariants are checked every 2 s: every committed checkpoint and replay segment reads back
// (common/checkpoint, VerifyReplayDirectory), every metrics.jsonl line is valid JSON, env_steps,
// episodes and wall_time never go back and `update` never below the newest checkpoint that
// existed, the dashboard answers while a learner has been up for 15 s, and training makes
// progress after every fault (recovery: two new metrics lines with increasing update). Each
// fault must be detected (ExpectDetected), and a learner or launcher kill may lose at most one
// persist period of transitions at the ingest rate measured before it (plus a batch per actor);
// either failing is a violation, and any violation fails the soak (exit 1).
// Prints, and writes to --report, a markdown table: faults by kind, recoveries, the longest
// recovery, transitions lost per learner or launcher fault, invariant violations (target 0).
#include <poll.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <iomanip>
#include <optional>
#include <tuple>

#include "common/checkpoint/checkpoint_store.h"
#include "common/metrics/metrics_record.h"
#include "common/util/flags.h"
#include "learner/replay/replay_store.h"
#include "tests/support/processes.h"
#include "tests/support/rogue_publisher.h"

// Last: before Eigen's headers, it breaks their compilation (g++ 12).
#include <httplib.h>

namespace cfsnav::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr int kSide = 32, kUavs = 3, kStepsPerBatch = 5, kActors = 2;
constexpr double kPersistPeriodS = 5;  // replay.persist_period_s of the soak's config
const std::vector<std::string> kKinds = {"actor_kill",    "actor_stop", "learner_kill",
                                         "launcher_kill", "disk_full",  "rogue"};

struct FaultStats {
  int injected = 0, recovered = 0;
  double longest_recovery_s = 0;
  std::vector<double> lost;        // transitions, per learner or launcher fault
  std::vector<double> lost_bound;  // what one persist period ingests, per such fault
};

class Soak {
  // One metrics line's numbers that the soak follows.
  struct Sample {
    double update = -1, env_steps = 0, episodes = 0, wall_time = 0, replay_size = 0, refused = 0, actors = 0;
  };

 public:
  Soak(fs::path dir, int port, int domain) : dir_(std::move(dir)), run_(dir_ / "run"), port_(port) {
    config_ = dir_ / "soak.pbtxt";
    std::ofstream(config_) << "env { num_uavs: " << kUavs << " max_episode_steps: 60 }\n"
                           << "camera { width: " << kSide << " height: " << kSide << " frame_stack: 2 }\n"
                           << "network { hidden_dim: 32 num_filters: 8 cfs { mlp_hidden: 8 } }\n"
                           << "sac { batch_size: 32 }\n"
                           << "replay { capacity: 20000 min_size_to_sample: 200 samples_per_insert: 4 "
                              "persist_period_s: "
                           << kPersistPeriodS << " }\n"
                           << "actor { steps_per_batch: " << kStepsPerBatch << " random_steps: 50 }\n"
                           << "learner { broadcast_every_updates: 20 metrics_every_updates: 20 }\n"
                           << "checkpoint { every_updates: 300 keep_last: 3 }\n"
                           << "dashboard { port: " << port_ << " }\n"
                           << "transport { domain_id: " << domain << " topic_prefix: \"chaos\" }\n";
  }

  // The run directory on a size-limited tmpfs when one can be mounted.
  void MountRunDirectory() {
    fs::create_directories(run_);
    tmpfs_ = ::mount("tmpfs", run_.c_str(), "tmpfs", 0, "size=256m") == 0;
    std::cout << (tmpfs_ ? "run directory on a 256 MB tmpfs: a full disk gives ENOSPC\n"
                         : "no tmpfs could be mounted: a full disk is RLIMIT_FSIZE on the learner (EFBIG)\n");
  }
  void Unmount() {
    if (tmpfs_) ::umount2(run_.c_str(), MNT_DETACH);
  }
  const char* DiskMode() const { return tmpfs_ ? "tmpfs, ENOSPC" : "RLIMIT_FSIZE, EFBIG"; }

  void StartLauncher() {
    launcher_ = Spawn("cfsnav-launch",
                      {"--config", config_, "--run-dir", run_, "--actors", std::to_string(kActors), "--max-restarts",
                       "1000", "--log-level", "info"},
                      dir_ / ("launch-" + std::to_string(launches_++) + ".log"));
    learner_seen_at_.reset();
  }
  void StopLauncher() {
    if (launcher_ > 0) {
      ::kill(launcher_, SIGTERM);
      WaitExit(launcher_, 120s);
    }
  }

  pid_t Learner() const {
    const auto p = PidsMatching("cfsnav-learner --run-dir " + run_.string());
    return p.empty() ? -1 : p.front();
  }
  std::vector<pid_t> Actors() const { return PidsMatching("cfsnav-actor --actor-id"); }

  // One fault of `kind`; returns once training has recovered from it (or 180 s after it ended).
  // Recovery time: from the fault's end (the kill; SIGCONT, the disk freed, the rogue stopped)
  // to the second metrics line since with a higher update than the one before it, written by a
  // new learner where the learner died.
  void Inject(const std::string& kind, std::mt19937_64* rng) {
    CheckInvariants();  // every line written before the fault is read
    const Sample before = latest_;
    const double ingest_rate = IngestRate(30s);
    const auto started = Clock::now();
    const int restarts_before = LauncherLines({"ended (signal 9); restarting"}),
              refused_writes_before = RefusedWriteLines();
    stats_[kind].injected++;
    const pid_t learner_before = Learner();
    const bool learner_dies = kind == "learner_kill" || kind == "launcher_kill";
    if (kind == "actor_kill" || kind == "actor_stop") {
      const auto actors = Actors();
      if (!actors.empty()) {
        const pid_t victim = actors[std::uniform_int_distribution<std::size_t>(0, actors.size() - 1)(*rng)];
        if (kind == "actor_kill") {
          ::kill(victim, SIGKILL);
        } else {
          // Longer than the learner's actor timeout (5 s), so that the stall is seen.
          ::kill(victim, SIGSTOP);
          Watch(std::chrono::seconds(std::uniform_int_distribution<int>(8, 15)(*rng)));
          ::kill(victim, SIGCONT);
        }
      }
    } else if (kind == "learner_kill") {
      newest_checkpoint_at_kill_ = NewestCheckpoint();
      if (learner_before > 0) ::kill(learner_before, SIGKILL);
    } else if (kind == "launcher_kill") {
      newest_checkpoint_at_kill_ = NewestCheckpoint();
      ::kill(launcher_, SIGKILL);
      WaitExit(launcher_, 30s);
    } else if (kind == "disk_full") {
      FillDisk(20s);
    } else if (kind == "rogue") {
      int published[2] = {-1, -1};
      if (::pipe(published) != 0) published[0] = published[1] = -1;
      const pid_t rogue = ::fork();
      if (rogue == 0) {
        if (published[0] >= 0) ::close(published[0]);
        ::_exit(PublishRogueBatches(config_, kSide, kUavs * kStepsPerBatch, published[1]));
      }
      if (published[1] >= 0) ::close(published[1]);
      // Its 20 s count from its first round of bad batches: beside a build, joining the domain
      // and matching the learner's reader can take much of them. The pipe reads as ready too
      // when the rogue ended before publishing (its exit code then says why).
      WatchUntil([&] { return published[0] < 0 || Ready(published[0]); }, 60s);
      if (published[0] >= 0) ::close(published[0]);
      Watch(20s);
      ::kill(rogue, SIGTERM);
      rogue_exit_ = WaitExit(rogue, 30s);
    }
    const auto ended = Clock::now();
    if (kind == "launcher_kill") {
      // Its children got SIGTERM (they stop with it): once they are gone, a new launcher.
      WatchUntil([&] { return Learner() < 0 && Actors().empty(); }, 120s);
      StartLauncher();
    }
    std::optional<Clock::time_point> new_learner_at;
    const auto recovered_now = [&] {
      if (!learner_dies) return ProgressSince(ended) >= 2;
      const pid_t now = Learner();
      if (now > 0 && now != learner_before && !new_learner_at) new_learner_at = Clock::now();
      return new_learner_at && ProgressSince(*new_learner_at) >= 2;
    };
    const bool recovered = WatchUntil(recovered_now, 180s);
    FaultStats& f = stats_[kind];
    if (recovered) {
      f.recovered++;
      f.longest_recovery_s = std::max(f.longest_recovery_s, SecondsSince(ended));
    } else {
      Violation(kind + " at " + std::to_string(static_cast<int>(Elapsed())) + " s: no progress within 180 s");
    }
    // Transitions the learner had accepted (as of its last line) that the restored replay lacks:
    // at most what one persist period ingests (replay.persist_period_s) at the rate measured
    // before the fault, plus a batch of each actor in flight.
    if (learner_dies && recovered) {
      const double lost = std::max(0.0, before.env_steps - restored_at_env_steps_);
      const double bound = ingest_rate * kPersistPeriodS + kActors * kUavs * kStepsPerBatch;
      f.lost.push_back(lost);
      f.lost_bound.push_back(bound);
      if (lost > bound) {
        Violation(kind + " at " + std::to_string(static_cast<int>(Elapsed())) + " s: " + std::to_string(lost) +
                  " transitions lost, more than one persist period's " + std::to_string(bound) + " (ingest " +
                  std::to_string(ingest_rate) + " steps/s)");
      }
    }
    ExpectDetected(kind, started, restarts_before, refused_writes_before, before);
  }

  // Each fault leaves the trace it should: a kill, the launcher's restart line; a stall, the
  // learner counting the actor lost; a full disk, a refused write in the learner's log; a rogue
  // publisher, refused batches.
  void ExpectDetected(const std::string& kind, Clock::time_point started, int restarts_before,
                      int refused_writes_before, const Sample& before) {
    const auto during = [&](const std::function<bool(const Sample&)>& seen) {
      for (const auto& [t, line] : lines_seen_) {
        if (t >= started && seen(line)) return true;
      }
      return false;
    };
    std::string missed;
    if ((kind == "actor_kill" || kind == "learner_kill") &&
        LauncherLines({"ended (signal 9); restarting"}) <= restarts_before) {
      missed = "the launcher never said it restarted the killed process";
    } else if (kind == "actor_stop" && !during([](const Sample& l) { return l.actors < kActors; })) {
      missed = "the learner never counted the stopped actor lost";
    } else if (kind == "disk_full" && RefusedWriteLines() <= refused_writes_before) {
      missed = "the learner logged no write the full disk refused";
    } else if (kind == "rogue" && !during([&](const Sample& l) { return l.refused > before.refused; })) {
      missed = "the learner refused none of the rogue's batches (the rogue publisher's exit code: " +
               std::to_string(rogue_exit_) + ")";
    }
    if (!missed.empty()) {
      Violation(kind + " at " + std::to_string(static_cast<int>(Elapsed())) + " s not detected: " + missed);
    }
  }

  // Whether `fd` has something to read, or its writer closed it.
  static bool Ready(int fd) {
    pollfd p{fd, POLLIN, 0};
    return ::poll(&p, 1, 0) > 0;
  }

  // Checks the invariants every 2 s for `d`.
  void Watch(std::chrono::seconds d) {
    WatchUntil([] { return false; }, d);
  }
  bool WatchUntil(const std::function<bool()>& done, std::chrono::seconds limit) {
    const auto end = Clock::now() + limit;
    while (Clock::now() < end) {
      CheckInvariants();
      if (done()) return true;
      std::this_thread::sleep_for(2s);
    }
    return false;
  }

  void Begin() { started_ = Clock::now(); }
  double Elapsed() const { return SecondsSince(started_); }

  std::string Report(int minutes, uint64_t seed) const {
    std::ostringstream r;
    r << "Chaos soak: " << minutes << " min, seed " << seed << ", disk full by " << DiskMode() << ", " << checks_
      << " invariant checks, " << lines_ << " metrics lines read\n\n"
      << "| fault | injected | recovered | longest recovery (s) | transitions lost per fault (mean / max) | "
         "bound: one persist period (smallest) |\n"
      << "|---|---|---|---|---|---|\n";
    for (const std::string& k : kKinds) {
      const auto it = stats_.find(k);
      const FaultStats s = it == stats_.end() ? FaultStats{} : it->second;
      r << "| " << k << " | " << s.injected << " | " << s.recovered << " | " << std::fixed << std::setprecision(1)
        << s.longest_recovery_s << " | ";
      if (s.lost.empty()) {
        r << "- | - |\n";
      } else {
        double sum = 0, most = 0, tightest = s.lost_bound.front();
        for (double l : s.lost) sum += l, most = std::max(most, l);
        for (double b : s.lost_bound) tightest = std::min(tightest, b);
        r << std::setprecision(0) << sum / static_cast<double>(s.lost.size()) << " / " << most << " | " << tightest
          << " |\n";
      }
    }
    r << "\nLearner log lines about writes the full disk refused (checkpoint, replay, metrics): " << RefusedWriteLines()
      << "\n";
    r << "\nInvariant violations: " << violations_.size() << "\n";
    for (const std::string& v : violations_) r << "- " << v << "\n";
    return r.str();
  }
  int violations() const { return static_cast<int>(violations_.size()); }

 private:
  double NewestCheckpoint() const {
    const auto files = checkpoint::CheckpointStore(run_.string(), 3).List();
    return files.empty() ? 0 : std::stod(fs::path(files.back()).stem().string().substr(5));
  }

  // Lines read after `at` whose update is above the line before them.
  int ProgressSince(Clock::time_point at) const {
    int n = 0;
    double previous = -1;
    for (const auto& [t, line] : lines_seen_) {
      if (t <= at) continue;
      if (previous >= 0 && line.update > previous) ++n;
      previous = line.update;
    }
    return n;
  }

  // env steps/s over the lines read in the last `window` (0 with fewer than two).
  double IngestRate(std::chrono::seconds window) const {
    const auto from = Clock::now() - window;
    const auto first =
        std::find_if(lines_seen_.begin(), lines_seen_.end(), [&](const auto& e) { return e.first >= from; });
    if (first == lines_seen_.end()) return 0;
    const auto& last = lines_seen_.back();
    const double dt = std::chrono::duration<double>(last.first - first->first).count();
    return dt > 0 ? std::max(0.0, last.second.env_steps - first->second.env_steps) / dt : 0;
  }

  // Lines of every launcher's log holding any of `texts`.
  int LauncherLines(std::initializer_list<std::string_view> texts) const {
    int n = 0;
    for (int i = 0; i < launches_; ++i) {
      std::istringstream log(ReadFile(dir_ / ("launch-" + std::to_string(i) + ".log")));
      for (std::string line; std::getline(log, line);) {
        n += std::any_of(texts.begin(), texts.end(),
                         [&](std::string_view t) { return line.find(t) != std::string::npos; });
      }
    }
    return n;
  }
  // The learner's lines about writes the full disk refused (ENOSPC on the tmpfs, EFBIG under
  // RLIMIT_FSIZE).
  int RefusedWriteLines() const { return LauncherLines({"No space left on device", "File too large"}); }

  void Violation(const std::string& what) {
    std::cout << "VIOLATION: " << what << std::endl;
    violations_.push_back(what);
  }

  void FillDisk(std::chrono::seconds hold) {
    if (tmpfs_) {
      const fs::path filler = run_ / "filler";
      {
        std::ofstream out(filler, std::ios::binary);
        const std::string block(1 << 20, 'x');
        while (out.write(block.data(), static_cast<std::streamsize>(block.size()))) {
        }
      }
      std::cout << "disk full (ENOSPC) for " << hold.count() << " s\n";
      Watch(hold);
      fs::remove(filler);
    } else if (const pid_t l = Learner(); l > 0) {
      struct rlimit tiny {
        1 << 10, RLIM_INFINITY
      };
      struct rlimit before {};
      ::prlimit(l, RLIMIT_FSIZE, &tiny, &before);
      Watch(hold);
      ::prlimit(l, RLIMIT_FSIZE, &before, nullptr);
    }
  }

  void CheckInvariants() {
    ++checks_;
    // Committed checkpoints read back (one deleted by keep_last meanwhile is no loss).
    for (const std::string& f : checkpoint::CheckpointStore(run_.string(), 3).List()) {
      auto p = checkpoint::ReadCheckpoint(f);
      if (!p.ok() && fs::exists(f)) Violation("checkpoint does not read back: " + p.status().message());
    }
    if (const Status s = learner::replay::VerifyReplayDirectory(run_.string()); !s.ok()) {
      Violation("replay does not read back: " + s.message());
    }
    ReadNewLines();
    // The dashboard answers while a learner has been up for 15 s.
    const bool up = Learner() > 0;
    if (!up) {
      learner_seen_at_.reset();
    } else if (!learner_seen_at_) {
      learner_seen_at_ = Clock::now();
    } else if (SecondsSince(*learner_seen_at_) > 15) {
      httplib::Client client("127.0.0.1", port_);
      client.set_connection_timeout(5);
      client.set_read_timeout(5);
      const auto t = Clock::now();
      auto res = client.Get("/api/status");
      if (!res || res->status != 200) {
        Violation("the dashboard did not answer at " + std::to_string(static_cast<int>(Elapsed())) + " s");
      } else {
        longest_dashboard_s_ = std::max(longest_dashboard_s_, SecondsSince(t));
      }
    }
  }

  // Every complete metrics.jsonl line parses; the totals never go back.
  void ReadNewLines() {
    std::ifstream in(run_ / "metrics.jsonl", std::ios::binary);
    if (!in) return;
    in.seekg(static_cast<std::streamoff>(offset_));
    std::string line;
    while (std::getline(in, line)) {
      if (in.eof()) break;  // no newline yet: a line being written
      offset_ += line.size() + 1;
      ++lines_;
      auto r = metrics::MetricsRecord::Parse(line);
      if (!r.ok()) {
        Violation("metrics.jsonl line " + std::to_string(lines_) + " is not valid JSON: " + r.status().message());
        continue;
      }
      Sample s{r->Get("update").value_or(-1),     r->Get("env_steps").value_or(0),   r->Get("episodes").value_or(0),
               r->Get("wall_time").value_or(0),   r->Get("replay_size").value_or(0), r->Get("refused").value_or(0),
               r->Get("actors").value_or(kActors)};
      restored_at_env_steps_ = r->Get("replay_restored_at_env_steps").value_or(restored_at_env_steps_);
      for (const auto& [name, now, was] : {std::tuple{"env_steps", s.env_steps, latest_.env_steps},
                                           std::tuple{"episodes", s.episodes, latest_.episodes},
                                           std::tuple{"wall_time", s.wall_time, latest_.wall_time}}) {
        if (now < was) {
          Violation(std::string(name) + " went back from " + std::to_string(was) + " to " + std::to_string(now) +
                    " (line " + std::to_string(lines_) + ")");
        }
      }
      if (s.update < latest_.update && s.update < newest_checkpoint_at_kill_) {
        Violation("update went back to " + std::to_string(s.update) + ", below the checkpoint at " +
                  std::to_string(newest_checkpoint_at_kill_));
      }
      latest_ = s;
      lines_seen_.push_back({Clock::now(), s});
    }
  }

  fs::path dir_, run_, config_;
  int port_;
  bool tmpfs_ = false;
  int rogue_exit_ = 0;  // the last rogue publisher's (PublishRogueBatches)
  pid_t launcher_ = -1;
  int launches_ = 0;
  Clock::time_point started_ = Clock::now();
  std::optional<Clock::time_point> learner_seen_at_;
  std::map<std::string, FaultStats> stats_;
  std::vector<std::string> violations_;
  std::vector<std::pair<Clock::time_point, Sample>> lines_seen_;  // every line, as read
  std::size_t offset_ = 0;
  int64_t lines_ = 0, checks_ = 0;
  Sample latest_;
  double newest_checkpoint_at_kill_ = 0, restored_at_env_steps_ = 0;

 public:
  double longest_dashboard_s_ = 0;
};

int Main(int argc, char** argv) {
  int64_t minutes = 30, seed = 1;
  std::string report_path = "runs/chaos/report.md";
  FlagParser flags("chaos_soak", "A local cluster under random faults, its invariants checked throughout.");
  flags.AddInt("minutes", &minutes, {1, 10000}, "how long to run (default 30)");
  flags.AddInt("seed", &seed, {0, int64_t{1} << 62}, "the faults' random seed (default 1)");
  flags.AddString("report", &report_path, "where to write the markdown report (default runs/chaos/report.md)");
  if (const Status s = flags.Parse(argc, argv); !s.ok()) {
    std::cerr << s.message() << "\n";
    return 2;
  }
  const fs::path dir = FreshTempDir("cfsnav_chaos_");
  Soak soak(dir, 18000 + static_cast<int>(::getpid() % 2000), TestDomainId(53));
  soak.MountRunDirectory();
  soak.StartLauncher();
  std::mt19937_64 rng(static_cast<uint64_t>(seed));
  std::vector<std::string> order = kKinds;
  std::shuffle(order.begin(), order.end(), rng);
  soak.Begin();
  std::cout << "warming up (the first updates)" << std::endl;
  soak.Watch(60s);
  std::size_t round = 0;
  while (soak.Elapsed() < static_cast<double>(minutes) * 60) {
    std::string kind = round < order.size()
                           ? order[round]
                           : kKinds[std::uniform_int_distribution<std::size_t>(0, kKinds.size() - 1)(rng)];
    // One full disk (the brief's); further ones only as a kill of something else.
    if (kind == "disk_full" && round >= order.size()) kind = "actor_kill";
    ++round;
    std::cout << "[" << static_cast<int>(soak.Elapsed()) << " s] fault " << round << ": " << kind << std::endl;
    soak.Inject(kind, &rng);
    soak.Watch(std::chrono::seconds(std::uniform_int_distribution<int>(10, 40)(rng)));
  }
  soak.StopLauncher();
  std::string report = soak.Report(static_cast<int>(minutes), static_cast<uint64_t>(seed));
  std::ostringstream dash;
  dash << std::fixed << std::setprecision(3) << soak.longest_dashboard_s_;
  report += "\nLongest dashboard answer (/api/status): " + dash.str() + " s\n";
  std::cout << "\n" << report;
  fs::create_directories(fs::path(report_path).parent_path());
  std::ofstream(report_path) << report;
  soak.Unmount();
  if (soak.violations() == 0) fs::remove_all(dir);
  return soak.violations() == 0 ? 0 : 1;
}

}  // namespace
}  // namespace cfsnav::testing

int main(int argc, char** argv) { return cfsnav::testing::Main(argc, argv); }
