// cfsnav-bench-train: time to a good policy, end to end. It runs a config (the quick start by
// default) as README does, through cfsnav-launch (learner, actors, validation during training),
// once per precision x actor count x seed, one run at a time, until the first validation at or
// above --target is written (eval.jsonl) or --max-seconds pass. Per run it reports:
//   - the update of that validation, the learner's wall time at that update (what cfsnav-study
//     calls time to 90 %) and the time from launch until the validation's line was written (what
//     a user waits);
//   - updates/s and UAV steps/s over the learner's run;
//   - where the time went: the CPU seconds of the learner, the actors and the validations (from
//     /proc, sampled every 0.5 s), as shares of the machine's cores; the trainer thread's time
//     profile (waiting for the rate limiter, sampling, SAC updates, broadcasts, checkpoints,
//     reports: metrics learner_seconds_*) and the actors' (policy inference, physics, cameras,
//     rewards, DDS transport, held back by the learner: seconds_*), as shares of their wall time.
// Per configuration, the medians over the seeds. Markdown to stdout and <out>/train.md; every
// run's directory is kept under <out>. Exit 1 when a run failed to start or ended by itself
// before it reached the target or the time limit.
//   build/bin/cfsnav-bench-train [--config configs/quickstart.pbtxt] [--precisions bf16,fp32]
//       [--actors 1,2,4] [--seeds 7,8,9] [--target 0.9] [--max-seconds 600]
//       [--out runs/bench-train] [--domain 97] [--set field=value]...
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "actor/eval/run_curves.h"
#include "common/config/config_loader.h"
#include "common/metrics/metrics_record.h"
#include "common/metrics/validation_log.h"
#include "common/util/flags.h"
#include "tests/support/processes.h"

namespace {

using namespace cfsnav;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The CPU seconds of the processes below one launcher, by role, each process's largest reading
// kept (a validation ends between two samples: up to one sampling period of its CPU is missed).
class CpuSampler {
 public:
  explicit CpuSampler(pid_t root) : root_(root), ticks_(static_cast<double>(::sysconf(_SC_CLK_TCK))) {}

  void Sample() {
    std::map<pid_t, pid_t> parent;
    std::map<pid_t, double> cpu;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/proc", ec)) {
      const std::string name = e.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      // pid (comm) state ppid ... utime(14) stime(15): the fields after the last ')'.
      const std::string stat = testing::ReadFile(e.path() / "stat");
      const std::size_t close = stat.rfind(')');
      if (close == std::string::npos) continue;
      std::istringstream fields(stat.substr(close + 2));
      std::vector<std::string> f;
      for (std::string x; fields >> x && f.size() < 13;) f.push_back(x);
      if (f.size() < 13) continue;
      const pid_t pid = static_cast<pid_t>(std::stol(name));
      parent[pid] = static_cast<pid_t>(std::stol(f[1]));
      cpu[pid] = (std::stod(f[11]) + std::stod(f[12])) / ticks_;
    }
    for (const auto& [pid, seconds] : cpu) {
      if (!Below(pid, parent)) continue;
      if (!roles_.contains(pid)) roles_[pid] = RoleOf(pid);
      largest_[pid] = std::max(largest_[pid], seconds);
    }
  }
  // CPU seconds of the processes whose program is `role` (cfsnav-learner, cfsnav-actor, cfsnav-eval).
  double Seconds(const std::string& role) const {
    double sum = 0;
    for (const auto& [pid, seconds] : largest_) sum += roles_.at(pid) == role ? seconds : 0;
    return sum;
  }

 private:
  bool Below(pid_t pid, const std::map<pid_t, pid_t>& parent) const {
    for (int depth = 0; depth < 8; ++depth) {
      const auto up = parent.find(pid);
      if (up == parent.end() || up->second <= 1) return false;
      if (up->second == root_) return true;
      pid = up->second;
    }
    return false;
  }
  static std::string RoleOf(pid_t pid) {
    const std::string cmdline = testing::ReadFile("/proc/" + std::to_string(pid) + "/cmdline");
    return fs::path(cmdline.substr(0, cmdline.find('\0'))).filename().string();
  }

  pid_t root_;
  double ticks_;
  std::map<pid_t, std::string> roles_;
  std::map<pid_t, double> largest_;
};

// The trainer's and the actors' time profiles in a metrics line, as named there.
const char* const kTrainerParts[] = {"wait", "sample", "update", "broadcast", "checkpoint", "report"};
const char* const kActorParts[] = {"policy", "physics", "camera", "reward", "transport", "held_back", "other"};

struct RunResult {
  std::string precision;
  int actors = 0;
  uint64_t seed = 0;
  bool started = false, reached = false, ended_early = false;
  int64_t updates_to_target = 0;
  double learner_seconds_to_target = NAN, launch_seconds_to_target = NAN;
  double updates_per_s = NAN, steps_per_s = NAN;
  double wall = 0;  // the learner's, at its last metrics line
  // Shares of the machine's cores over the launch-to-stop time.
  double cpu_learner = 0, cpu_actors = 0, cpu_validation = 0;
  std::map<std::string, double> trainer_share, actor_share;  // of the trainer's / the actors' wall time
  std::string last_validation;                               // "update: success %" of the newest
};

RunResult RunOnce(const fs::path& config, const std::string& precision, int actors, uint64_t seed, double target,
                  double max_seconds, int domain, const std::vector<std::string>& sets, const fs::path& out) {
  RunResult r;
  r.precision = precision;
  r.actors = actors;
  r.seed = seed;
  const std::string name = precision + "-a" + std::to_string(actors) + "-s" + std::to_string(seed);
  const fs::path dir = out / name, run = dir / "run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string p = precision == "bf16" ? "BF16" : "FP32";
  std::vector<std::string> args = {"--config", config.string(), "--run-dir", run.string()};
  std::vector<std::string> overrides = {
      "seed=" + std::to_string(seed), "actor.num_actors=" + std::to_string(actors),    "sac.precision=" + p,
      "actor.precision=" + p,         "transport.domain_id=" + std::to_string(domain), "dashboard.port=0"};
  overrides.insert(overrides.end(), sets.begin(), sets.end());  // the caller's come last: they win
  for (const std::string& s : overrides) args.insert(args.end(), {"--set", s});
  const auto launched = Clock::now();
  const pid_t launcher = testing::Spawn("cfsnav-launch", args, dir / "launch.log");
  if (launcher <= 0) return r;
  r.started = true;
  CpuSampler cpu(launcher);
  auto last_progress = Clock::now();
  while (true) {
    std::this_thread::sleep_for(500ms);
    cpu.Sample();
    const std::vector<metrics::ValidationResult> v = metrics::ReadValidationLog((run / "eval.jsonl").string());
    if (!v.empty()) {
      r.last_validation =
          std::to_string(v.back().update) + ": " + std::to_string(std::lround(100 * v.back().success_rate)) + " %";
    }
    if (std::any_of(v.begin(), v.end(), [&](const auto& x) { return x.success_rate >= target; })) {
      r.reached = true;
      r.launch_seconds_to_target = testing::SecondsSince(launched);
      break;
    }
    if (TryReap(launcher)) {
      r.ended_early = true;
      break;
    }
    if (testing::SecondsSince(launched) > max_seconds) break;
    if (testing::SecondsSince(last_progress) >= 15) {
      const std::string line = testing::LastLine(run / "metrics.jsonl");
      std::printf("  %s %4.0f s: update %.0f, env steps %.0f, validation %s\n", name.c_str(),
                  testing::SecondsSince(launched), testing::Field(line, "update"), testing::Field(line, "env_steps"),
                  r.last_validation.empty() ? "none yet" : r.last_validation.c_str());
      std::fflush(stdout);
      last_progress = Clock::now();
    }
  }
  const double seconds = testing::SecondsSince(launched);
  const int cores = static_cast<int>(std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN)));
  r.cpu_learner = cpu.Seconds("cfsnav-learner") / (cores * seconds);
  r.cpu_actors = cpu.Seconds("cfsnav-actor") / (cores * seconds);
  r.cpu_validation = cpu.Seconds("cfsnav-eval") / (cores * seconds);
  if (!r.ended_early) {
    ::kill(launcher, SIGTERM);
    testing::WaitExit(launcher, 180s);
  }
  const auto last = metrics::MetricsRecord::Parse(testing::LastLine(run / "metrics.jsonl"));
  if (last.ok()) {
    r.wall = last->Get("wall_time").value_or(NAN);
    r.updates_per_s = last->Get("update").value_or(NAN) / r.wall;
    r.steps_per_s = last->Get("env_steps").value_or(NAN) / r.wall;
    double trainer_total = 0;
    for (const char* part : kTrainerParts) {
      trainer_total += r.trainer_share[part] = last->Get(std::string("learner_seconds_") + part).value_or(0);
    }
    for (auto& [part, share] : r.trainer_share) share = trainer_total > 0 ? share / trainer_total : NAN;
    double actor_total = 0;
    for (const auto& [id, values] : last->per_actor()) {
      for (const char* part : kActorParts) {
        const double s = last->GetActor(id, std::string("seconds_") + part).value_or(0);
        r.actor_share[part] += s;
        actor_total += s;
      }
    }
    for (auto& [part, share] : r.actor_share) share = actor_total > 0 ? share / actor_total : NAN;
  }
  const actor::eval::RunQuality q = actor::eval::QualityOf(actor::eval::ReadRunCurves(run.string()), target);
  if (q.reached) {
    r.updates_to_target = q.updates;
    r.learner_seconds_to_target = q.seconds;
  }
  return r;
}

double Median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, x);
  return text;
}
std::string Percent(double fraction) { return Fixed(100 * fraction, 0); }

std::string Report(const std::vector<RunResult>& runs, const std::string& command, double target) {
  std::ostringstream md;
  md << "Time to " << Percent(target) << " % validation: `" << command << "`\n\n"
     << "| precision | actors | seed | updates to target | learner s to target | launch s to target | updates/s | "
        "UAV steps/s | CPU learner / actors / validation (% of cores) | trainer: update / wait / other (%) | "
        "actors: policy / physics / camera / reward / transport / held back / other (%) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RunResult& r : runs) {
    const auto t = [&](const char* part) {
      return Percent(r.trainer_share.count(part) ? r.trainer_share.at(part) : NAN);
    };
    const auto a = [&](const char* part) { return Percent(r.actor_share.count(part) ? r.actor_share.at(part) : NAN); };
    double trainer_other = 0;
    for (const char* part : {"sample", "broadcast", "checkpoint", "report"})
      trainer_other += r.trainer_share.count(part) ? r.trainer_share.at(part) : 0;
    md << "| " << r.precision << " | " << r.actors << " | " << r.seed << " | "
       << (r.reached ? std::to_string(r.updates_to_target)
                     : std::string(r.ended_early ? "ended first" : "not reached") +
                           (r.last_validation.empty() ? "" : " (last " + r.last_validation + ")"))
       << " | " << Fixed(r.learner_seconds_to_target, 0) << " | " << Fixed(r.launch_seconds_to_target, 0) << " | "
       << Fixed(r.updates_per_s, 1) << " | " << Fixed(r.steps_per_s, 0) << " | " << Percent(r.cpu_learner) << " / "
       << Percent(r.cpu_actors) << " / " << Percent(r.cpu_validation) << " | " << t("update") << " / " << t("wait")
       << " / " << Percent(trainer_other) << " | " << a("policy") << " / " << a("physics") << " / " << a("camera")
       << " / " << a("reward") << " / " << a("transport") << " / " << a("held_back") << " / " << a("other") << " |\n";
  }
  md << "\nMedians over the seeds (of the runs that reached the target, for the times):\n\n"
     << "| precision | actors | reached | updates to target | learner s to target | launch s to target | "
        "updates/s | UAV steps/s |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  std::vector<std::pair<std::string, int>> configs;
  for (const RunResult& r : runs) {
    if (std::find(configs.begin(), configs.end(), std::pair{r.precision, r.actors}) == configs.end())
      configs.emplace_back(r.precision, r.actors);
  }
  for (const auto& [precision, actors] : configs) {
    std::vector<double> updates, learner_s, launch_s, ups, sps;
    int reached = 0, n = 0;
    for (const RunResult& r : runs) {
      if (r.precision != precision || r.actors != actors) continue;
      ++n;
      ups.push_back(r.updates_per_s);
      sps.push_back(r.steps_per_s);
      if (!r.reached) continue;
      ++reached;
      updates.push_back(static_cast<double>(r.updates_to_target));
      learner_s.push_back(r.learner_seconds_to_target);
      launch_s.push_back(r.launch_seconds_to_target);
    }
    md << "| " << precision << " | " << actors << " | " << reached << " of " << n << " | " << Fixed(Median(updates), 0)
       << " | " << Fixed(Median(learner_s), 0) << " | " << Fixed(Median(launch_s), 0) << " | " << Fixed(Median(ups), 1)
       << " | " << Fixed(Median(sps), 0) << " |\n";
  }
  return md.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path = "configs/quickstart.pbtxt", out_dir = "runs/bench-train", precisions = "bf16,fp32";
  std::vector<int64_t> actor_counts = {1, 2, 4}, seeds = {7, 8, 9};
  double target = 0.9, max_seconds = 600;
  int64_t domain = 97;
  std::vector<std::string> sets;
  FlagParser flags("cfsnav-bench-train",
                   "A config trained end to end until validation first reaches a target: times, speeds, profile.");
  flags.AddString("config", &config_path, "the config to train (default configs/quickstart.pbtxt)");
  flags.AddString("precisions", &precisions, "bf16, fp32 or both, comma-separated (default bf16,fp32)");
  flags.AddIntList("actors", &actor_counts, {1, 64}, "actor.num_actors values (default 1,2,4)");
  flags.AddIntList("seeds", &seeds, {0, int64_t{1} << 40}, "seeds per configuration (default 7,8,9)");
  flags.AddDouble("target", &target, {0.01, 1}, "the validation success to reach, a fraction (default 0.9)");
  flags.AddDouble("max-seconds", &max_seconds, {10, 86400}, "a run's limit from launch (default 600)");
  flags.AddString("out", &out_dir, "where the runs and train.md go (default runs/bench-train)");
  flags.AddInt("domain", &domain, {0, 230}, "the runs' DDS domain (default 97)");
  flags.AddRepeated("set", &sets, "a config override passed to every run (field=value)");
  if (const Status s = flags.Parse(argc, argv); !s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 2;
  }
  if (flags.help_requested()) {
    std::cout << flags.Usage();
    return 0;
  }
  std::vector<std::string> modes;
  std::istringstream list(precisions);
  for (std::string m; std::getline(list, m, ',');) {
    if (m != "bf16" && m != "fp32") {
      std::fprintf(stderr, "--precisions: '%s' is neither bf16 nor fp32\n", m.c_str());
      return 2;
    }
    modes.push_back(m);
  }
  if (modes.empty()) {
    std::fprintf(stderr, "--precisions: empty\n");
    return 2;
  }
  if (auto c = LoadConfigFile(config_path); !c.ok()) {
    std::fprintf(stderr, "%s\n", c.status().message().c_str());
    return 2;
  }
  std::ostringstream command;
  command << "cfsnav-bench-train --config " << config_path << " --precisions " << precisions << " --actors ";
  for (std::size_t k = 0; k < actor_counts.size(); ++k) command << (k ? "," : "") << actor_counts[k];
  command << " --seeds ";
  for (std::size_t k = 0; k < seeds.size(); ++k) command << (k ? "," : "") << seeds[k];
  command << " --target " << target << " --max-seconds " << max_seconds;
  for (const std::string& s : sets) command << " --set " << s;
  const fs::path out = fs::absolute(out_dir);
  fs::create_directories(out);
  std::vector<RunResult> runs;
  bool ok = true;
  for (const std::string& mode : modes) {
    for (const int64_t actors : actor_counts) {
      for (const int64_t seed : seeds) {
        std::printf("%s, %lld actors, seed %lld\n", mode.c_str(), static_cast<long long>(actors),
                    static_cast<long long>(seed));
        std::fflush(stdout);
        runs.push_back(RunOnce(fs::absolute(config_path), mode, static_cast<int>(actors), static_cast<uint64_t>(seed),
                               target, max_seconds, static_cast<int>(domain), sets, out));
        const RunResult& r = runs.back();
        if (!r.started || r.ended_early) ok = false;
        std::printf("  -> %s: %s updates, %s s from launch, %s updates/s, %s UAV steps/s\n",
                    r.reached ? "reached" : "not reached",
                    r.reached ? std::to_string(r.updates_to_target).c_str() : "-",
                    Fixed(r.launch_seconds_to_target, 0).c_str(), Fixed(r.updates_per_s, 1).c_str(),
                    Fixed(r.steps_per_s, 0).c_str());
        std::fflush(stdout);
        // Written after every run: a long benchmark cut short keeps what it measured.
        std::ofstream(out / "train.md") << Report(runs, command.str(), target);
      }
    }
  }
  std::cout << "\n" << Report(runs, command.str(), target);
  return ok ? 0 : 1;
}
