// The local cluster as a user runs it: cfsnav-launch with a learner and two actors, real
// processes and real DDS on loopback (a domain of the test's own). kill -9 an actor: the
// launcher restarts it and training continues; kill -9 the learner: it comes back and resumes
// from its checkpoint (updates continue, not from zero); the run ends by itself at
// --max-updates with exit code 0, and the update-to-data ratio held. Then what a user does next
// with the run directory: cfsnav-eval on its newest checkpoint, and on every checkpoint it kept.
// And kill -9 the launcher: what it started stops with it.
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "common/checkpoint/checkpoint_store.h"
#include "common/metrics/validation_log.h"
#include "tests/support/processes.h"

namespace cfsnav::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A small cluster's config: it trains in seconds, checkpoints every 100 updates, on a DDS
// domain of this test process's own; `extra` is appended.
void WriteClusterConfig(const fs::path& config, const std::string& extra) {
  std::ofstream(config)
      << extra
      << "env { num_uavs: 4 max_episode_steps: 60 }\n"
         "camera { width: 32 height: 32 frame_stack: 2 }\n"
         "network { hidden_dim: 64 num_filters: 8 cfs { mlp_hidden: 16 } }\n"
         "sac { batch_size: 32 }\n"
         "replay { capacity: 20000 min_size_to_sample: 200 samples_per_insert: 8 error_buffer: 1024 }\n"
         "actor { steps_per_batch: 5 random_steps: 50 status_period_s: 0.5 }\n"
         "learner { broadcast_every_updates: 10 metrics_every_updates: 10 }\n"
         "checkpoint { every_updates: 100 }\n"
         "dashboard { port: 0 }\n"
         "transport { domain_id: "
      << TestDomainId(29) << " }\n";
}

// A fresh temporary directory <prefix><pid> holding that config; the run directory and the
// launcher's log go there too.
struct Cluster {
  fs::path dir, config, run, out;
};
Cluster MakeCluster(const std::string& prefix, const std::string& extra = "") {
  const fs::path dir = FreshTempDir(prefix);
  WriteClusterConfig(dir / "cluster.pbtxt", extra);
  return {dir, dir / "cluster.pbtxt", dir / "run", dir / "launch.log"};
}

TEST(CfsnavLaunchTest, SurvivesKilledActorAndLearnerStopsAtMaxUpdatesAndIsEvaluated) {
  const Cluster cluster = MakeCluster("cfsnav_launch_");
  // Plain references, not a structured binding: the lambdas below capture them (clang < 16).
  const fs::path &dir = cluster.dir, &config = cluster.config, &run = cluster.run, &out = cluster.out;
  // Stopped on any early return (a failed ASSERT): a cluster left running trains beside later tests.
  ScopedChild launcher(Spawn(
      "cfsnav-launch",
      {"--config", config, "--run-dir", run, "--actors", "2", "--max-updates", "1200", "--log-level", "info"}, out));
  ASSERT_GE(launcher.pid(), 0);
  const fs::path metrics = run / "metrics.jsonl";
  const auto updates = [&] { return Field(LastLine(metrics), "update"); };
  ASSERT_TRUE(WaitFor([&] { return updates() >= 200; }, 90s)) << ReadFile(out);
  // Transitions came from both actors, and both act with a policy the learner broadcast. On a
  // fast CPU the learner can reach 200 updates on one actor's transitions before the other's
  // first ones arrive (CI, 2026-12-20: actor 1 had none at 1.8 s), so this waits for both.
  const auto both_feed_it = [&] {
    const std::string line = LastLine(metrics);
    return ActorField(line, 0, "ingested_steps") > 0 && ActorField(line, 1, "ingested_steps") > 0;
  };
  ASSERT_TRUE(WaitFor(both_feed_it, 60s)) << LastLine(metrics);
  const std::string at200 = LastLine(metrics);
  EXPECT_EQ(Field(at200, "actors"), 2) << at200;
  for (int id : {0, 1}) {
    EXPECT_GT(ActorField(at200, id, "ingested_steps"), 0) << at200;
    EXPECT_GE(ActorField(at200, id, "policy_version"), 1) << at200;
    EXPECT_GE(ActorField(at200, id, "policy_latency_ms"), 0) << at200;
  }
  KillMatching("cfsnav-actor --actor-id 1 --config " + config.string());
  ASSERT_TRUE(WaitFor([&] { return updates() >= 450; }, 90s)) << ReadFile(out);
  const double before_kill = updates();
  const std::string at450 = LastLine(metrics);
  EXPECT_GT(ActorField(at450, 0, "policy_version"), ActorField(at200, 0, "policy_version")) << at200 << "\n" << at450;
  EXPECT_GT(ActorField(at450, 1, "ingested_steps"), 0) << at450;  // the restarted actor 1 too
  KillMatching("cfsnav-learner --run-dir " + run.string());
  const int exit_code = launcher.Wait(180s);
  const std::string log = ReadFile(out);
  ASSERT_EQ(exit_code, 0) << log;
  EXPECT_NE(log.find("actor-1 ended (signal 9); restarting"), std::string::npos) << log;
  EXPECT_NE(log.find("learner ended (signal 9); restarting"), std::string::npos) << log;
  // The actors carried on through the learner's restart: actor 0 never ended, actor 1 once.
  EXPECT_EQ(log.find("actor-0 ended"), std::string::npos) << log;
  EXPECT_EQ(log.find("actor-1 ended"), log.rfind("actor-1 ended")) << log;
  // It resumed from a checkpoint at least 100 updates in, at most what it had reached.
  std::smatch m;
  const std::regex resume_line(
      "resumed from checkpoint at update (\\d+) \\(policy version (\\d+), env steps (\\d+)\\)");
  ASSERT_TRUE(std::regex_search(log, m, resume_line)) << log;
  const double resumed = std::stod(m[1]), version_at_resume = std::stod(m[2]);
  // The replay came back with it, and the run totals went on from where they had got to.
  EXPECT_NE(log.find("replay restored from"), std::string::npos) << log;
  const std::regex totals_line("run totals go on from env steps (\\d+)");
  ASSERT_TRUE(std::regex_search(log, m, totals_line)) << log;
  const double steps_at_resume = std::stod(m[1]);
  EXPECT_GE(version_at_resume, resumed / 10);  // broadcast every 10 updates, and it continued
  EXPECT_GE(resumed, 100);
  EXPECT_LE(resumed, before_kill);
  EXPECT_EQ(updates(), 1200);
  const std::string last = LastLine(metrics);
  EXPECT_GT(Field(last, "policy_version"), version_at_resume) << last;
  for (int id : {0, 1}) EXPECT_GT(ActorField(last, id, "policy_version"), version_at_resume) << last;
  EXPECT_NE(log.find("stopping (learner finished)"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "ckpt-000000001200.pb"));
  // wall_time is the run's total: the first line after the resume (where the update count goes
  // back) is later than every line of the first session up to the checkpoint it resumed from.
  std::vector<std::pair<double, double>> times;  // (update, wall_time) per line
  std::istringstream lines(ReadFile(metrics));
  for (std::string line; std::getline(lines, line);) {
    if (auto r = metrics::MetricsRecord::Parse(line); r.ok())
      times.emplace_back(*r->Get("update"), *r->Get("wall_time"));
  }
  std::size_t resume = 1;
  while (resume < times.size() && times[resume].first > times[resume - 1].first) ++resume;
  ASSERT_LT(resume, times.size()) << "no resume in metrics.jsonl";
  double before = 0;
  for (std::size_t i = 0; i < resume && times[i].first <= resumed; ++i) before = times[i].second;
  EXPECT_GE(times[resume].second, before) << "wall_time restarted at the resume";
  // The update-to-data ratio held since the resume: with 8 samples per inserted step, minimum
  // size 200 and error buffer 1024, the rate limiter keeps 8 x inserted - sampled within
  // 1600 +- 1024, and the restored limiter started inside that range, so what changed since
  // is within +-2048 (inserted: steps accepted since; those of episodes whose steps were lost
  // during the restart are orphans, neither inserted nor counted). env_steps is the run's total.
  const double inserted = Field(LastLine(metrics), "env_steps") - steps_at_resume;
  EXPECT_GT(steps_at_resume, 0);
  const double since = 1200 - resumed;
  EXPECT_NEAR(8 * inserted - 32 * since, 0, 2048) << "updates since resume " << since << ", inserted " << inserted;

  const auto eval = [&](std::vector<std::string> args, const fs::path& log) {
    for (const char* a : {"--scenario", "playground/cube:1", "--episodes", "2", "--jobs", "2"}) args.push_back(a);
    const pid_t pid = Spawn("cfsnav-eval", args, log);
    return pid < 0 ? -3 : WaitExit(pid, 180s);
  };
  // The run directory: its newest checkpoint.
  ASSERT_EQ(eval({"--checkpoint", run, "--out", dir / "newest"}, dir / "newest.log"), 0)
      << ReadFile(dir / "newest.log");
  EXPECT_NE(ReadFile(dir / "newest" / "results.json").find("\"updates\":1200,\"actions\":\"mean\""), std::string::npos)
      << ReadFile(dir / "newest" / "results.json");
  // Every checkpoint kept (the newest 3), oldest first, sampled actions, and the curves.
  ASSERT_EQ(eval({"--checkpoint", run, "--every-checkpoint", "--stochastic", "--label", "run", "--out", dir / "every"},
                 dir / "every.log"),
            0)
      << ReadFile(dir / "every.log");
  std::ifstream csv(dir / "every" / "results.csv");
  std::string line;
  std::vector<std::string> rows;
  std::getline(csv, line);  // header
  while (std::getline(csv, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u) << ReadFile(dir / "every" / "results.csv");
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string updates = std::to_string(1000 + 100 * i);
    EXPECT_NE(rows[i].find("," + updates + ",sampled,playground/cube:1,8,"), std::string::npos) << rows[i];
  }
  EXPECT_GT(fs::file_size(dir / "every" / "checkpoints.png"), 1000u);
  // --every-checkpoint on a file is one clear error line, exit code 2.
  EXPECT_EQ(eval({"--checkpoint", run / "checkpoints" / "ckpt-000000001200.pb", "--every-checkpoint"}, dir / "bad.log"),
            2);
  EXPECT_NE(ReadFile(dir / "bad.log").find("--every-checkpoint takes run directories"), std::string::npos)
      << ReadFile(dir / "bad.log");
  fs::remove_all(dir);
}

// eval.every_updates: the launcher validates every checkpoint on that grid, one line each in
// eval.jsonl, and the final one after the learner finished; the best is kept as best.pb although
// keep_last 1 deleted its ckpt- file (each grid checkpoint is pinned until its validation ran).
// (When the learner sees a validation depends on timing: telemetry_test checks its gauges.)
TEST(CfsnavLaunchTest, ValidatesEveryCheckpointOnTheGridAndKeepsTheBest) {
  const Cluster cluster = MakeCluster("cfsnav_launch_validation_", "eval { every_updates: 200 episodes: 1 }\n");
  const fs::path &dir = cluster.dir, &run = cluster.run, &out = cluster.out;
  // Runs the launcher until the learner has `updates` updates; its exit status.
  const auto launch_until = [&](const char* updates) {
    ScopedChild launcher(Spawn("cfsnav-launch",
                               {"--config", cluster.config, "--run-dir", run, "--actors", "1", "--max-updates", updates,
                                "--set", "checkpoint.keep_last=1", "--log-level", "info"},
                               out));
    return launcher.pid() < 0 ? -1 : launcher.Wait(240s);
  };
  ASSERT_EQ(launch_until("600"), 0) << ReadFile(out);
  const std::string log = ReadFile(out);
  EXPECT_NE(log.find("validating " + (run / "checkpoints" / "ckpt-000000000200.pb").string() + " (nice 19"),
            std::string::npos)
      << log;
  const std::vector<metrics::ValidationResult> lines = metrics::ReadValidationLog((run / "eval.jsonl").string());
  ASSERT_FALSE(lines.empty()) << log;
  std::vector<int64_t> updates;
  for (const auto& v : lines) {
    updates.push_back(v.update);
    EXPECT_EQ(v.uav_episodes, 4);  // 1 episode of the config's 4 UAVs
    EXPECT_GE(v.best_success_rate, v.success_rate);
  }
  // The grid, although the niced validations run behind the learner.
  EXPECT_EQ(updates, (std::vector<int64_t>{200, 400, 600})) << log;
  EXPECT_TRUE(checkpoint::CheckpointStore(run.string(), 1).ListPinned().empty()) << log;
  const auto best = checkpoint::ReadCheckpoint((run / "checkpoints" / "best.pb").string());
  ASSERT_TRUE(best.ok()) << best.status().message();
  EXPECT_EQ(best->updates(), lines.back().best_update);
  EXPECT_EQ(checkpoint::CheckpointStore(run.string(), 1).List().size(), 1u);
  // Resumed for 100 more updates, less than every_updates: its final checkpoint is validated
  // all the same, and nothing before it again.
  ASSERT_EQ(launch_until("700"), 0) << ReadFile(out);
  const std::vector<metrics::ValidationResult> after = metrics::ReadValidationLog((run / "eval.jsonl").string());
  ASSERT_EQ(after.size(), lines.size() + 1) << ReadFile(out);
  EXPECT_EQ(after.back().update, 700) << ReadFile(out);
  fs::remove_all(dir);
}

// The pins a stopped launcher left are the next one's queue: a run trained to 400 without
// validation, whose 200 only a stopped launcher's pin still holds, is validated at 200 (the
// pin), 400 (on the grid) and its final 500 when validation comes on.
TEST(CfsnavLaunchTest, ARelaunchValidatesThePinsTheLastLauncherLeft) {
  const Cluster cluster = MakeCluster("cfsnav_launch_pins_");
  const fs::path &dir = cluster.dir, &run = cluster.run, &out = cluster.out;
  const auto launch_until = [&](const char* updates, std::vector<std::string> extra) {
    std::vector<std::string> args = {"--config", cluster.config,  "--run-dir", run,     "--actors",
                                     "1",        "--max-updates", updates,     "--set", "checkpoint.keep_last=3"};
    args.insert(args.end(), extra.begin(), extra.end());
    ScopedChild launcher(Spawn("cfsnav-launch", args, out));
    return launcher.pid() < 0 ? -1 : launcher.Wait(240s);
  };
  ASSERT_EQ(launch_until("400", {}), 0) << ReadFile(out);
  const checkpoint::CheckpointStore store(run.string(), 3);
  ASSERT_EQ(store.List().size(), 3u) << ReadFile(out);  // 200, 300, 400
  ASSERT_TRUE(store.Pin(store.List().front()).ok());
  fs::remove(store.List().front());  // as keep-last deletes it: only the pin has 200 now
  ASSERT_EQ(launch_until("500", {"--set", "eval.every_updates=200", "--set", "eval.episodes=1"}), 0) << ReadFile(out);
  std::vector<int64_t> updates;
  for (const auto& v : metrics::ReadValidationLog((run / "eval.jsonl").string())) updates.push_back(v.update);
  EXPECT_EQ(updates, (std::vector<int64_t>{200, 400, 500})) << ReadFile(out);
  EXPECT_TRUE(store.ListPinned().empty()) << ReadFile(out);
  fs::remove_all(dir);
}

// --validate-only (docker-compose's validator): the validation alone, on a run directory that
// another process trains; it validates the grid as checkpoints appear and stops on SIGTERM.
// It takes no flag of the training.
TEST(CfsnavLaunchTest, AValidatorAloneValidatesTheGridOfARunItDoesNotTrain) {
  const Cluster cluster = MakeCluster("cfsnav_launch_validator_");
  const fs::path &dir = cluster.dir, &run = cluster.run, &out = cluster.out;
  ScopedChild training(Spawn("cfsnav-launch",
                             {"--config", cluster.config, "--run-dir", run, "--actors", "1", "--max-updates", "400",
                              "--set", "checkpoint.keep_last=3"},
                             dir / "training.log"));
  const std::vector<std::string> validator_args = {
      "--config", cluster.config.string(),  "--run-dir", run.string(),     "--validate-only",
      "--set",    "eval.every_updates=200", "--set",     "eval.episodes=1"};
  ScopedChild validator(Spawn("cfsnav-launch", validator_args, out));
  const auto validated = [&] {
    std::vector<int64_t> updates;
    for (const auto& v : metrics::ReadValidationLog((run / "eval.jsonl").string())) updates.push_back(v.update);
    return updates;
  };
  EXPECT_EQ(training.Wait(240s), 0) << ReadFile(dir / "training.log");
  EXPECT_TRUE(WaitFor([&] { return validated().size() >= 2; }, 120s)) << ReadFile(out);
  EXPECT_EQ(validator.Stop(), 0) << ReadFile(out);
  EXPECT_EQ(validated(), (std::vector<int64_t>{200, 400})) << ReadFile(out);
  EXPECT_TRUE(fs::exists(run / "checkpoints" / "best.pb"));

  std::vector<std::string> with_actors = validator_args;
  with_actors.insert(with_actors.end(), {"--actors", "2"});
  EXPECT_EQ(WaitExit(Spawn("cfsnav-launch", with_actors, dir / "bad.log"), 30s), 2);
  EXPECT_NE(ReadFile(dir / "bad.log").find("--validate-only runs no learner or actors"), std::string::npos)
      << ReadFile(dir / "bad.log");
  // A config without validation: nothing to do, said in one line, a clean exit.
  std::vector<std::string> without = validator_args;
  without.insert(without.end(), {"--set", "eval.every_updates=0"});
  EXPECT_EQ(WaitExit(Spawn("cfsnav-launch", without, dir / "off.log"), 30s), 0) << ReadFile(dir / "off.log");
  EXPECT_NE(ReadFile(dir / "off.log").find("nothing to validate"), std::string::npos) << ReadFile(dir / "off.log");
  fs::remove_all(dir);
}

// A validation scenario that does not exist is refused before anything starts: one line, exit 2.
TEST(CfsnavLaunchTest, ABadValidationScenarioIsRefusedBeforeTheRunStarts) {
  const Cluster cluster =
      MakeCluster("cfsnav_launch_bad_validation_", "eval { every_updates: 100 scenarios: \"moon/cube:2\" }\n");
  const pid_t launcher = Spawn("cfsnav-launch", {"--config", cluster.config, "--run-dir", cluster.run}, cluster.out);
  EXPECT_EQ(WaitExit(launcher, 60s), 2) << ReadFile(cluster.out);
  const std::string log = ReadFile(cluster.out);
  EXPECT_NE(log.find("eval.scenarios"), std::string::npos) << log;
  EXPECT_NE(log.find("moon"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(cluster.run / "metrics.jsonl")) << log;
  fs::remove_all(cluster.dir);
}

// kill -9 the launcher itself: the learner and the actors it started stop too (a clean stop:
// the learner writes its final checkpoint) instead of running on as orphans.
TEST(CfsnavLaunchTest, AKilledLauncherTakesItsProcessesAlong) {
  const Cluster cluster = MakeCluster("cfsnav_launch_orphans_");
  const fs::path &dir = cluster.dir, &config = cluster.config, &run = cluster.run, &out = cluster.out;
  const pid_t launcher = Spawn("cfsnav-launch", {"--config", config, "--run-dir", run, "--actors", "2"}, out);
  ASSERT_GE(launcher, 0);
  const std::string mine = "--config " + config.string();
  ASSERT_TRUE(WaitFor([&] { return Field(LastLine(run / "metrics.jsonl"), "update") >= 50; }, 90s)) << ReadFile(out);
  EXPECT_EQ(CountMatching(mine), 4);  // the launcher, the learner and two actors
  const double update_at_kill = Field(LastLine(run / "metrics.jsonl"), "update");
  ::kill(launcher, SIGKILL);
  EXPECT_EQ(WaitExit(launcher, 10s), -2);
  const bool stopped = WaitFor([&] { return CountMatching(mine) == 0; }, 60s);
  const int left = CountMatching(mine);
  if (!stopped) KillMatching(mine);
  ASSERT_TRUE(stopped) << left << " processes left running after the launcher died";
  // The learner stopped cleanly: its newest checkpoint reads back and is at or past the update
  // it had logged (the periodic ones, every 100, are before it).
  const std::vector<std::string> checkpoints = checkpoint::CheckpointStore(run.string(), 1).List();
  ASSERT_FALSE(checkpoints.empty());
  const auto newest = checkpoint::ReadCheckpoint(checkpoints.back());
  ASSERT_TRUE(newest.ok()) << newest.status().message();
  EXPECT_GE(static_cast<double>(newest->updates()), update_at_kill) << "no shutdown checkpoint";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cfsnav::testing
