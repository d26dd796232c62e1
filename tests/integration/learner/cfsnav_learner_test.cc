// cfsnav-learner as a process, with a real cfsnav-actor on loopback DDS (a domain of each
// test's own). A rogue publisher process sends NaN, wrong-schema, oversized, wrongly shaped and
// out-of-bounds batches into the same topic: every one is refused and counted by reason and
// training goes on. A corrupt newest checkpoint: the learner says which one it skips
// and resumes from the one before, keeping the corrupt file; every one corrupt: it refuses to
// start unless --fresh, which sets them aside. A second learner on the same run
// directory, and a replay too big for memory or for the disk, are refused with a clear error.
// kill -9 mid-run: the restarted learner restores its replay and trains at once, and the
// actors follow its policy although its version is below theirs. A stopped, then
// dead, actor holds back neither the learner nor the other actor. With DDS Security on, the
// authorised actor trains; a participant with another CA's certificate, or none, gets nothing in
// or out; an actor's identity may not publish policies nor write in another actor's partition,
// and its batches claiming another actor's id are refused and counted.
#include <sys/mount.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "common/config/config_loader.h"
#include "common/config/config_override.h"
#include "common/dds/topics.h"
#include "common/util/stop_signal.h"
#include "tests/support/processes.h"
#include "tests/support/rogue_publisher.h"

namespace cfsnav::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr int kSide = 32, kUavs = 3, kStepsPerBatch = 5, kRogueRounds = 10;

class CfsnavLearnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = FreshTempDir("cfsnav_learner_" + test + "_");
    config_ = dir_ / "learner.pbtxt";
    run_ = dir_ / "run";
    const int domain = TestDomainId(31 + std::hash<std::string>{}(test) % 97);
    std::ofstream(config_) << "env { num_uavs: " << kUavs << " max_episode_steps: 40 }\n"
                           << "camera { width: " << kSide << " height: " << kSide << " frame_stack: 2 }\n"
                           << "network { hidden_dim: 32 num_filters: 8 cfs { mlp_hidden: 8 } }\n"
                           << "sac { batch_size: 32 }\n"
                           << "replay { capacity: 5000 min_size_to_sample: 100 samples_per_insert: 4 }\n"
                           << "actor { steps_per_batch: " << kStepsPerBatch << " random_steps: 20 }\n"
                           << "learner { broadcast_every_updates: 10 metrics_every_updates: 10 }\n"
                           << "checkpoint { every_updates: 100 keep_last: 3 }\n"
                           << "dashboard { port: 0 }\n"
                           << "transport { domain_id: " << domain << " topic_prefix: \"learner_test\" }\n";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  pid_t StartLearner(int max_updates, const std::string& log, const std::vector<std::string>& learner_flags = {}) {
    std::vector<std::string> args = {"--config", config_, "--run-dir",
                                     run_,       "--set", "learner.max_updates=" + std::to_string(max_updates)};
    args.insert(args.end(), overrides_.begin(), overrides_.end());
    args.insert(args.end(), learner_flags.begin(), learner_flags.end());
    return Spawn("cfsnav-learner", args, dir_ / log);
  }
  pid_t StartActor(int id = 0) {
    std::vector<std::string> args = {"--config", config_, "--actor-id", std::to_string(id)};
    args.insert(args.end(), overrides_.begin(), overrides_.end());
    return Spawn("cfsnav-actor", args, dir_ / ("actor" + (id == 0 ? std::string() : std::to_string(id)) + ".log"));
  }

  // A learner and one actor until the learner stops at `updates` (first.log, actor.log).
  void TrainTo(int updates) {
    const pid_t learner = StartLearner(updates, "first.log");
    const pid_t actor = StartActor();
    ASSERT_TRUE(learner > 0 && actor > 0);
    const int learner_exit = WaitExit(learner, 120s);
    ::kill(actor, SIGTERM);
    EXPECT_EQ(WaitExit(actor, 30s), 0) << ReadFile(dir_ / "actor.log");
    ASSERT_EQ(learner_exit, 0) << ReadFile(dir_ / "first.log");
  }

  fs::path dir_, config_, run_;
  std::vector<std::string> overrides_;  // --set flags of every process started
};

TEST_F(CfsnavLearnerTest, RefusesEveryRogueBatchByReasonAndTrainsOn) {
  const pid_t learner = StartLearner(1000000, "learner.log");
  const pid_t actor = StartActor();
  const pid_t rogue = ::fork();
  ASSERT_TRUE(learner > 0 && actor > 0 && rogue >= 0);
  if (rogue == 0) ::_exit(PublishRogueBatches(config_, kSide, kUavs * kStepsPerBatch));
  const fs::path metrics = run_ / "metrics.jsonl";
  const auto refused = [&](const std::string& line, const char* reason) {
    return Field(line, std::string("refused_") + reason);
  };
  const bool all_counted = WaitFor([&] { return refused(LastLine(metrics), "oversized") >= kRogueRounds; }, 90s);
  ::kill(rogue, SIGTERM);
  EXPECT_EQ(WaitExit(rogue, 30s), 0);
  // Training goes on after the attack.
  const double after_attack = Field(LastLine(metrics), "update");
  const bool trained_on = WaitFor([&] { return Field(LastLine(metrics), "update") >= after_attack + 100; }, 60s);
  ::kill(learner, SIGTERM);
  const int learner_exit = WaitExit(learner, 60s);
  ::kill(actor, SIGTERM);
  EXPECT_EQ(WaitExit(actor, 30s), 0) << ReadFile(dir_ / "actor.log");
  ASSERT_EQ(learner_exit, 0) << ReadFile(dir_ / "learner.log");
  const std::string last = LastLine(metrics);
  EXPECT_TRUE(all_counted && trained_on) << last;
  // Each round sends one batch of each kind (two of the wrong shape), so the counts agree up to
  // the one round the last metrics line may not have seen whole.
  const double rounds = refused(last, "oversized");
  EXPECT_GE(rounds, kRogueRounds) << last;
  for (const char* reason : {"non_finite", "action_bounds", "schema_version", "out_of_bounds"}) {
    EXPECT_NEAR(refused(last, reason), rounds, 1) << reason << ": " << last;
  }
  EXPECT_NEAR(refused(last, "shape"), 2 * rounds, 2) << last;  // a short frame, another image size
  const double all = refused(last, "non_finite") + refused(last, "action_bounds") + refused(last, "schema_version") +
                     refused(last, "oversized") + refused(last, "shape") + refused(last, "out_of_bounds");
  EXPECT_EQ(Field(last, "refused"), all) << last;
  EXPECT_GT(ActorField(last, 0, "ingested_steps"), 0) << last;
  EXPECT_EQ(ActorField(last, 77, "ingested_steps"), -1) << last;  // nothing of the rogue's got in
}

// Where the time goes (cfsnav-bench-train's profile): the trainer's parts and each actor's,
// every part measured, and each profile adding up to about the time its process ran.
TEST_F(CfsnavLearnerTest, TheMetricsLineCarriesTheTrainersAndEachActorsTimeProfile) {
  TrainTo(200);
  const std::string last = LastLine(run_ / "metrics.jsonl");
  const double wall = Field(last, "wall_time");
  double trainer = 0;
  for (const char* part : {"wait", "sample", "update", "broadcast", "checkpoint", "report"}) {
    const double s = Field(last, std::string("learner_seconds_") + part);
    EXPECT_GE(s, 0) << part << ": " << last;
    trainer += s;
  }
  EXPECT_GT(Field(last, "learner_seconds_update"), 0) << last;
  EXPECT_LE(trainer, wall + 0.01) << last;
  EXPECT_GT(trainer, 0.8 * wall) << last;
  double actor = 0;
  for (const char* part : {"policy", "physics", "camera", "reward", "transport", "held_back", "other"}) {
    const double s = ActorField(last, 0, std::string("seconds_") + part);
    EXPECT_GE(s, 0) << part << ": " << last;
    actor += s;
  }
  for (const char* part : {"policy", "physics", "camera", "transport"}) {
    EXPECT_GT(ActorField(last, 0, std::string("seconds_") + part), 0) << part << ": " << last;
  }
  // The actor started beside the learner and reports every second.
  EXPECT_GT(actor, 0.5 * wall - 2) << last;
  EXPECT_LT(actor, wall + 5) << last;
}

TEST_F(CfsnavLearnerTest, ResumesFromThePreviousCheckpointWhenTheNewestIsCorrupt) {
  ASSERT_NO_FATAL_FAILURE(TrainTo(200));  // checkpoints at 100 and 200
  const fs::path newest = run_ / "checkpoints" / "ckpt-000000000200.pb";
  ASSERT_TRUE(fs::exists(newest) && fs::exists(run_ / "checkpoints" / "ckpt-000000000100.pb"));
  {
    std::fstream f(newest, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(newest) / 2));
    f.put('\x5a');
  }
  const auto corrupt_size = fs::file_size(newest);
  // Nothing to train: it resumes, stops at once (max_updates reached) and checkpoints.
  const pid_t again = StartLearner(100, "second.log");
  ASSERT_GT(again, 0);
  const int second_exit = WaitExit(again, 60s);
  const std::string log = ReadFile(dir_ / "second.log");
  ASSERT_EQ(second_exit, 0) << log;
  EXPECT_NE(log.find("skipping checkpoint"), std::string::npos) << log;
  EXPECT_NE(log.find(newest.filename().string()), std::string::npos) << log;
  EXPECT_NE(log.find("resumed from checkpoint at update 100 (policy version"), std::string::npos) << log;
  EXPECT_TRUE(fs::exists(newest) && fs::file_size(newest) == corrupt_size);  // kept for inspection
}

// Every checkpoint corrupt: the learner refuses to start (exit 2, naming each) and changes
// nothing; with --fresh it sets them aside as <name>.corrupt, kept, and trains from update 0
// without keep-last deleting its new checkpoints as older than the corrupt ones.
TEST_F(CfsnavLearnerTest, WithEveryCheckpointCorruptItRefusesToStartUnlessFresh) {
  ASSERT_NO_FATAL_FAILURE(TrainTo(200));  // checkpoints at 100 and 200
  std::vector<fs::path> corrupt;
  for (const auto& e : fs::directory_iterator(run_ / "checkpoints")) {
    if (e.path().filename().string().starts_with("ckpt-")) corrupt.push_back(e.path());
  }
  ASSERT_GE(corrupt.size(), 2u);
  for (const fs::path& f : corrupt) fs::resize_file(f, fs::file_size(f) / 2);

  const pid_t refused = StartLearner(300, "refused.log");
  ASSERT_GT(refused, 0);
  EXPECT_EQ(WaitExit(refused, 60s), 2);
  const std::string why = ReadFile(dir_ / "refused.log");
  EXPECT_NE(why.find("is corrupt (" + std::to_string(corrupt.size()) + ")"), std::string::npos) << why;
  EXPECT_NE(why.find("--fresh"), std::string::npos) << why;
  std::map<fs::path, std::uintmax_t> sizes;
  for (const fs::path& f : corrupt) {
    EXPECT_NE(why.find(f.filename().string()), std::string::npos) << f << "\n" << why;
    ASSERT_TRUE(fs::exists(f)) << f;
    sizes[f] = fs::file_size(f);
  }

  const pid_t fresh = StartLearner(300, "fresh.log", {"--fresh"});
  const pid_t actor_again = StartActor();
  ASSERT_TRUE(fresh > 0 && actor_again > 0);
  const int fresh_exit = WaitExit(fresh, 120s);
  ::kill(actor_again, SIGTERM);
  WaitExit(actor_again, 30s);
  const std::string log = ReadFile(dir_ / "fresh.log");
  ASSERT_EQ(fresh_exit, 0) << log;
  EXPECT_NE(log.find("was corrupt: starting fresh"), std::string::npos) << log;
  for (const fs::path& f : corrupt) {
    const fs::path aside = f.string() + ".corrupt";
    EXPECT_TRUE(fs::exists(aside) && fs::file_size(aside) == sizes[f]) << aside;  // kept, as it was
  }
  EXPECT_TRUE(fs::exists(run_ / "checkpoints" / "ckpt-000000000300.pb"));  // the fresh run's, not deleted
}

// kill -9 of the learner mid-run: the restarted learner restores the replay it had persisted
// (at least as much as the last commit before the kill held), samples from it at once (the
// restored transitions are tagged: sampled_restored_fraction), and env_steps, episodes and
// wall_time go on from where they were; `update` from the checkpoint's.
TEST_F(CfsnavLearnerTest, AfterKill9TheReplayIsRestoredAndTrainingResumesAtOnce) {
  overrides_ = {"--set", "replay.persist_period_s=1"};
  const pid_t learner = StartLearner(1000000, "first.log");
  const pid_t actor = StartActor();
  ASSERT_TRUE(learner > 0 && actor > 0);
  const fs::path metrics = run_ / "metrics.jsonl";
  // Past two checkpoints, with a persisted replay above min_size_to_sample.
  ASSERT_TRUE(WaitFor(
      [&] {
        const std::string l = LastLine(metrics);
        return Field(l, "update") >= 250 && Field(l, "replay_persisted") >= 300;
      },
      120s))
      << ReadFile(dir_ / "first.log");
  const std::string before = LastLine(metrics);
  ::kill(learner, SIGKILL);
  ASSERT_EQ(WaitExit(learner, 30s), -2);
  const double persisted = Field(before, "replay_persisted");
  const auto restart = std::chrono::steady_clock::now();
  const pid_t again = StartLearner(1000000, "second.log");
  ASSERT_GT(again, 0);
  const auto lines_since_restart = [&] {
    std::vector<metrics::MetricsRecord> out;
    std::istringstream in(ReadFile(metrics));
    bool after = false;
    for (std::string line; std::getline(in, line);) {
      auto r = metrics::MetricsRecord::Parse(line);
      if (!r.ok()) continue;
      if (r->Get("replay_restored").value_or(0) > 0) after = true;
      if (after) out.push_back(*r);
    }
    return out;
  };
  // Training resumed: a line with an update done after the restart.
  ASSERT_TRUE(WaitFor([&] { return lines_since_restart().size() >= 3; }, 60s)) << ReadFile(dir_ / "second.log");
  const double resumed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - restart).count();
  ::kill(again, SIGTERM);
  ::kill(actor, SIGTERM);
  EXPECT_EQ(WaitExit(again, 60s), 0) << ReadFile(dir_ / "second.log");
  EXPECT_EQ(WaitExit(actor, 30s), 0) << ReadFile(dir_ / "actor.log");
  const std::string log = ReadFile(dir_ / "second.log");
  EXPECT_NE(log.find("replay restored from"), std::string::npos) << log;
  EXPECT_NE(log.find("sampling resumes at once"), std::string::npos) << log;
  // Updates within a few seconds of the restart (process start, DDS discovery and the restore
  // included), with no refill wait.
  EXPECT_LT(resumed_s, 20) << log;
  std::cout << "updates resumed " << resumed_s << " s after the restart; the learner said:\n"
            << log.substr(log.find("replay restored from"), 300) << "\n";
  const auto after = lines_since_restart();
  ASSERT_FALSE(after.empty());
  EXPECT_GE(*after[0].Get("replay_restored"), persisted) << log;
  EXPECT_GT(*after[0].Get("sampled_restored_fraction"), 0.5);  // the first batches are mostly old
  const double checkpoint_before = std::floor(Field(before, "update") / 100) * 100;
  double steps = Field(before, "env_steps"), episodes = Field(before, "episodes"), wall = Field(before, "wall_time");
  for (const metrics::MetricsRecord& r : after) {
    EXPECT_GE(*r.Get("update"), checkpoint_before);
    EXPECT_GE(*r.Get("env_steps"), steps);
    EXPECT_GE(*r.Get("episodes"), episodes);
    EXPECT_GE(*r.Get("wall_time"), wall);
    steps = *r.Get("env_steps");
    episodes = *r.Get("episodes");
    wall = *r.Get("wall_time");
  }
}

// kill -9 of the learner long after its checkpoint: the restarted learner resumes the
// checkpoint's policy version, far below what the actors act on. Both actors take its policy
// from the first sample they get (its incarnation is newer), with no refusal, instead of
// acting on the lost learner's policy until the new one's count passes theirs.
TEST_F(CfsnavLearnerTest, AfterKill9EveryActorFollowsTheRestartedLearnersLowerVersion) {
  overrides_ = {"--set", "checkpoint.every_updates=1000000"};  // checkpoints at shutdown only
  const pid_t first = StartLearner(200, "first.log");
  const pid_t actor = StartActor(), second_actor = StartActor(1);
  ASSERT_TRUE(first > 0 && actor > 0 && second_actor > 0);
  ASSERT_EQ(WaitExit(first, 120s), 0) << ReadFile(dir_ / "first.log");  // its checkpoint at 200
  const pid_t crashing = StartLearner(1000000, "second.log");
  ASSERT_GT(crashing, 0);
  const fs::path metrics = run_ / "metrics.jsonl";
  ASSERT_TRUE(WaitFor([&] { return Field(LastLine(metrics), "policy_version") >= 80; }, 120s))
      << ReadFile(dir_ / "second.log");
  ::kill(crashing, SIGKILL);
  ASSERT_EQ(WaitExit(crashing, 30s), -2);
  const double lost_version = Field(LastLine(metrics), "policy_version");
  const pid_t restarted = StartLearner(1000000, "third.log");
  ASSERT_GT(restarted, 0);
  // "first broadcast of learner incarnation ID: policy version V at update U"
  const std::regex first_broadcast(R"(first broadcast of learner incarnation ([0-9a-f]{16}): policy version (\d+))");
  std::smatch b;
  std::string restarted_log;
  ASSERT_TRUE(WaitFor(
      [&] {
        restarted_log = ReadFile(dir_ / "third.log");
        return std::regex_search(restarted_log, b, first_broadcast);
      },
      60s))
      << restarted_log;
  const std::string incarnation = b[1];
  const uint64_t first_version = std::stoull(b[2]);
  EXPECT_LT(first_version + 40, lost_version);  // what the actors would have refused until passed
  const std::regex taken("policy of learner incarnation " + incarnation + R"(: version (\d+))");
  const std::regex refused("refused policy version \\d+ of learner incarnation " + incarnation);
  for (const char* log_name : {"actor.log", "actor1.log"}) {
    std::string log;
    std::smatch t;
    ASSERT_TRUE(WaitFor(
        [&] {
          log = ReadFile(dir_ / log_name);
          return std::regex_search(log, t, taken);
        },
        30s))
        << log_name << ":\n"
        << log;
    EXPECT_LT(std::stoull(t[1]), lost_version) << log_name;
    EXPECT_FALSE(std::regex_search(log, refused)) << log_name << ":\n" << log;
    std::cout << log_name << " took version " << t[1] << " of the restarted learner (its first broadcast was "
              << first_version << ", the lost learner's last " << lost_version << ")\n";
  }
  ::kill(restarted, SIGTERM);
  ::kill(actor, SIGTERM);
  ::kill(second_actor, SIGTERM);
  EXPECT_EQ(WaitExit(restarted, 60s), 0) << ReadFile(dir_ / "third.log");
  EXPECT_EQ(WaitExit(actor, 30s), 0) << ReadFile(dir_ / "actor.log");
  EXPECT_EQ(WaitExit(second_actor, 30s), 0) << ReadFile(dir_ / "actor1.log");
}

// One learner per run directory (a second would interleave checkpoints and metrics), and a
// replay that cannot fit in memory is a clear error at start-up, not an OOM kill later.
TEST_F(CfsnavLearnerTest, ASecondLearnerOnItsRunDirectoryAndAnOversizedReplayAreRefused) {
  const pid_t first = StartLearner(1000, "first.log");
  ASSERT_GT(first, 0);
  ASSERT_TRUE(WaitFor([&] { return ReadFile(dir_ / "first.log").find("learner on") != std::string::npos; }, 60s))
      << ReadFile(dir_ / "first.log");
  const pid_t second = StartLearner(1000, "second.log");
  EXPECT_EQ(WaitExit(second, 60s), 2);
  const std::string refused = ReadFile(dir_ / "second.log");
  EXPECT_NE(refused.find("is in use by another learner (pid " + std::to_string(first) + ")"), std::string::npos)
      << refused;
  ::kill(first, SIGTERM);
  EXPECT_EQ(WaitExit(first, 60s), 0) << ReadFile(dir_ / "first.log");
  const pid_t huge = Spawn("cfsnav-learner",
                           {"--config", config_, "--run-dir", run_, "--set", "replay.capacity=100000000", "--set",
                            "camera.width=84", "--set", "camera.height=84"},
                           dir_ / "huge.log");
  EXPECT_EQ(WaitExit(huge, 60s), 2);
  const std::string log = ReadFile(dir_ / "huge.log");
  EXPECT_NE(log.find("replay.capacity = 100000000: replay needs"), std::string::npos) << log;
}

// A replay whose files could outgrow the disk is refused at start-up, naming the field; a disk
// budget that fits is accepted. The run directory is an 8 MB tmpfs (root only: skipped without).
TEST_F(CfsnavLearnerTest, AReplayThatCouldOutgrowTheDiskIsRefusedAndABudgetThatFitsIsNot) {
  const fs::path small = dir_ / "small";
  fs::create_directories(small);
  if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=8m") != 0) GTEST_SKIP() << "no tmpfs can be mounted here";
  const auto start = [&](const std::vector<std::string>& more, const std::string& log) {
    std::vector<std::string> args = {"--config", config_, "--run-dir", small / "run", "--set", "replay.capacity=20000"};
    args.insert(args.end(), more.begin(), more.end());
    return Spawn("cfsnav-learner", args, dir_ / log);
  };
  const int refused_exit = WaitExit(start({}, "refused.log"), 60s);
  const std::string refused = ReadFile(dir_ / "refused.log");
  const pid_t fits = start({"--set", "replay.persist_disk_budget_mb=4"}, "fits.log");
  const bool started =
      WaitFor([&] { return ReadFile(dir_ / "fits.log").find("learner on") != std::string::npos; }, 60s);
  ::kill(fits, SIGTERM);
  const int fits_exit = WaitExit(fits, 60s);
  ::umount2(small.c_str(), MNT_DETACH);
  EXPECT_EQ(refused_exit, 2) << refused;
  EXPECT_NE(refused.find("replay.persist_disk_budget_mb = 0: the replay files may take"), std::string::npos) << refused;
  EXPECT_TRUE(started) << ReadFile(dir_ / "fits.log");
  EXPECT_EQ(fits_exit, 0) << ReadFile(dir_ / "fits.log");
}

// Stops (SIGSTOP: alive but silent, its DDS acks and all) then kills actor 1 while actor 0 goes
// on: the learner keeps training and broadcasting, and actor 0 keeps receiving policies, through
// both. Cyclone takes up to its participant lease (10 s) to drop a silent reader; until then
// the policy writer must not wait for it.
TEST_F(CfsnavLearnerTest, AStalledThenDeadActorHoldsBackNeitherTheLearnerNorTheOtherActor) {
  // A policy of ~5 MB, as large as a writer's history cache is not: a reliable write of it waits
  // for every matched reader's acknowledgement.
  overrides_ = {"--set", "network.hidden_dim=1024"};
  const pid_t learner = StartLearner(1000000, "learner.log");
  const pid_t actor0 = StartActor(0), actor1 = StartActor(1);
  ASSERT_TRUE(learner > 0 && actor0 > 0 && actor1 > 0);
  const fs::path metrics = run_ / "metrics.jsonl";
  const auto both_going = [&] {
    const std::string l = LastLine(metrics);
    return Field(l, "update") >= 50 && ActorField(l, 0, "policy_version") > 0 && ActorField(l, 1, "policy_version") > 0;
  };
  ASSERT_TRUE(WaitFor(both_going, 120s)) << LastLine(metrics) << ReadFile(dir_ / "learner.log");
  // In each phase, over windows of 3 s: updates advance, and so does actor 0's policy version.
  const auto goes_on_for = [&](const char* phase, int windows) {
    for (int w = 0; w < windows; ++w) {
      const std::string before = LastLine(metrics);
      std::this_thread::sleep_for(3s);
      const std::string after = LastLine(metrics);
      EXPECT_GT(Field(after, "update"), Field(before, "update")) << phase << ", window " << w << ": " << after;
      EXPECT_GT(ActorField(after, 0, "policy_version"), ActorField(before, 0, "policy_version"))
          << phase << ", window " << w << ": " << after;
    }
  };
  ::kill(actor1, SIGSTOP);
  goes_on_for("actor 1 stopped", 5);  // 15 s: past the lease, so also after Cyclone drops it
  ::kill(actor1, SIGKILL);
  EXPECT_EQ(WaitExit(actor1, 10s), -2);
  goes_on_for("actor 1 dead", 2);
  ::kill(learner, SIGTERM);
  EXPECT_EQ(WaitExit(learner, 60s), 0) << ReadFile(dir_ / "learner.log");
  ::kill(actor0, SIGTERM);
  EXPECT_EQ(WaitExit(actor0, 30s), 0) << ReadFile(dir_ / "actor.log");
}

// A participant of identity `identity` that publishes well-formed batches claiming actor
// `claimed` from actor `writer`'s partition and reads policies for 12 s, then writes "matched
// <max readers matched> policies <taken>" to `result` (or the error creating its endpoints).
// Returns the child's exit code.
int Intrude(const fs::path& config_path, const std::vector<std::string>& overrides, const std::string& identity,
            uint32_t writer, uint32_t claimed, const fs::path& result) {
  auto connection = ConnectAs(config_path, overrides, identity);
  if (!connection.ok()) return std::fprintf(stderr, "%s\n", connection.status().message().c_str()), 11;
  auto out = dds::Publisher<dds::TransitionBatchMsg>::Create(connection->get(), writer);
  auto in = dds::Subscriber<dds::PolicyMsg>::Create(connection->get());
  if (!out.ok() || !in.ok()) {
    std::ofstream(result) << (out.ok() ? in.status() : out.status()).message();
    return 0;
  }
  const std::vector<uint8_t> frame(kSide * kSide, 100);
  std::vector<dds::UavStepMsg> steps(1);
  steps[0].episode_start = true;
  steps[0].first_frame = steps[0].next_frame = frame;
  dds::TransitionBatchMsg batch;
  batch.actor_id = claimed;
  batch.height = batch.width = kSide;
  batch.steps = steps;
  int matched = 0, policies = 0;
  const auto end = std::chrono::steady_clock::now() + 12s;
  while (std::chrono::steady_clock::now() < end) {
    if (auto m = (*out)->Matched(); m.ok()) matched = std::max(matched, *m);
    (void)(*out)->Write(batch);
    ++batch.seq;
    if (auto n = (*in)->Take(100ms, 4, [](const dds::PolicyMsg&) {}); n.ok()) policies += *n;
  }
  std::ofstream(result) << "matched " << matched << " policies " << policies;
  return 0;
}

// An authorised actor's identity trying to publish policies: writes the error to `result`.
int PublishPolicyAsActor(const fs::path& config_path, const std::vector<std::string>& overrides,
                         const fs::path& result) {
  auto connection = ConnectAs(config_path, overrides, "actor-0");
  if (!connection.ok()) return std::fprintf(stderr, "%s\n", connection.status().message().c_str()), 11;
  auto writer = dds::Publisher<dds::PolicyMsg>::Create(connection->get());
  std::ofstream(result) << (writer.ok() ? std::string("created") : writer.status().message());
  return 0;
}

TEST_F(CfsnavLearnerTest, WithDdsSecurityOnlyTheRunsIdentitiesTakePart) {
  const fs::path certs = dir_ / "certs", foreign = dir_ / "foreign";
  for (const fs::path& pki : {certs, foreign}) {
    const std::string make =
        "deploy/make-certs.sh --out " + pki.string() + " --actors 2 > " + pki.string() + ".log 2>&1";
    ASSERT_EQ(std::system(make.c_str()), 0) << ReadFile(pki.string() + ".log");
  }
  overrides_ = {"--set", "transport.security.enabled=true", "--set", "transport.security.certs_dir=" + certs.string()};
  const pid_t learner = StartLearner(1000000, "learner.log");
  const pid_t actor = StartActor();
  ASSERT_TRUE(learner > 0 && actor > 0);
  const fs::path metrics = run_ / "metrics.jsonl";
  const bool trains = WaitFor(
      [&] {
        const std::string l = LastLine(metrics);
        return Field(l, "update") >= 50 && ActorField(l, 0, "policy_version") > 0;
      },
      120s);
  EXPECT_TRUE(trains) << LastLine(metrics) << ReadFile(dir_ / "learner.log") << ReadFile(dir_ / "actor.log");

  // Children (this process never opened DDS): another CA's "actor-1" and one without security,
  // each as actor 1; the run's own actor-0 asking for a policy writer; the run's own actor-1
  // publishing batches that claim to be actor 0's, from its own partition, and asking for a
  // writer in actor 0's partition.
  const std::vector<std::string> other_ca = {"transport.security.enabled=true",
                                             "transport.security.certs_dir=" + foreign.string()};
  const std::vector<std::string> no_security = {"transport.security.enabled=false"};
  const std::vector<std::string> own = {"transport.security.enabled=true",
                                        "transport.security.certs_dir=" + certs.string()};
  const fs::path foreign_result = dir_ / "foreign.result", plain_result = dir_ / "plain.result",
                 writer_result = dir_ / "writer.result", forged_result = dir_ / "forged.result",
                 partition_result = dir_ / "partition.result";
  std::vector<pid_t> children;
  for (const auto& run :
       std::vector<std::function<int()>>{[&] { return Intrude(config_, other_ca, "actor-1", 1, 1, foreign_result); },
                                         [&] { return Intrude(config_, no_security, "actor-1", 1, 1, plain_result); },
                                         [&] { return PublishPolicyAsActor(config_, own, writer_result); },
                                         [&] { return Intrude(config_, own, "actor-1", 1, 0, forged_result); },
                                         [&] { return Intrude(config_, own, "actor-1", 0, 0, partition_result); }}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      // Cyclone logs each failed handshake: into a file of the child's own.
      const std::string log = (dir_ / ("intruder" + std::to_string(children.size()) + ".log")).string();
      if (std::freopen(log.c_str(), "w", stderr) == nullptr) ::_exit(9);
      ::_exit(run());
    }
    children.push_back(child);
  }
  for (const pid_t child : children) EXPECT_EQ(WaitExit(child, 60s), 0);
  EXPECT_EQ(ReadFile(foreign_result), "matched 0 policies 0");
  EXPECT_EQ(ReadFile(plain_result), "matched 0 policies 0");
  const std::string refused = ReadFile(writer_result);
  EXPECT_NE(refused.find("dds_create_writer(learner_test/policy)"), std::string::npos) << refused;
  EXPECT_NE(refused.find("Not Allowed By Security"), std::string::npos) << refused;
  // actor-1's batches as actor 0 reached the learner (matched), which refused them all.
  EXPECT_EQ(ReadFile(forged_result).rfind("matched 1 policies ", 0), 0u) << ReadFile(forged_result);
  const std::string other_partition = ReadFile(partition_result);
  EXPECT_NE(other_partition.find("dds_create_writer(learner_test/transitions, partition actor-0)"), std::string::npos)
      << other_partition;
  EXPECT_NE(other_partition.find("Not Allowed By Security"), std::string::npos) << other_partition;

  ::kill(learner, SIGTERM);
  EXPECT_EQ(WaitExit(learner, 60s), 0) << ReadFile(dir_ / "learner.log");
  ::kill(actor, SIGTERM);
  EXPECT_EQ(WaitExit(actor, 30s), 0) << ReadFile(dir_ / "actor.log");
  const std::string last = LastLine(metrics);
  EXPECT_GT(ActorField(last, 0, "ingested_steps"), 0) << last;
  EXPECT_EQ(ActorField(last, 1, "ingested_steps"), -1) << last;  // nothing foreign got in
  // Every refusal is one of actor-1's batches claiming actor 0.
  EXPECT_GT(Field(last, "refused_identity"), 0) << last;
  EXPECT_EQ(Field(last, "refused"), Field(last, "refused_identity")) << last;
}

}  // namespace
}  // namespace cfsnav::testing
