// cfsnav-actor as a process, against the learner's side of real DDS on loopback: with no
// reader it holds its first batch instead of sending it into nothing; it publishes valid
// transition batches (within the learner's bounds), refuses a policy of another architecture, takes the right one (and
// acts with it), reports its status, refuses a forged version far ahead, follows a restarted
// learner (a later incarnation) whose version is lower, ignores an older learner, and exits 0
// on SIGTERM.
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include <gtest/gtest.h>

#include "common/config/config_loader.h"
#include "common/dds/topics.h"
#include "common/dds/wire.h"
#include "common/policy/policy.h"
#include "tests/support/processes.h"

namespace cfsnav {
namespace {

using namespace std::chrono_literals;

std::string ConfigText(int domain) {
  return "env { num_uavs: 3 max_episode_steps: 20 }\n"
         "camera { width: 32 height: 32 frame_stack: 2 }\n"
         "network { hidden_dim: 32 num_filters: 8 cfs { mlp_hidden: 8 } }\n"
         "actor { steps_per_batch: 5 random_steps: 0 status_period_s: 0.2 }\n"
         "transport { domain_id: " +
         std::to_string(domain) +
         " topic_prefix: \"itest\" }\n"
         "replay { min_size_to_sample: 128 }\n";
}

TEST(CfsnavActorTest, PublishesValidBatchesTakesTheRightPolicyAndStopsOnSigterm) {
  const int domain = testing::TestDomainId(13);
  const std::filesystem::path dir = testing::FreshTempDir("cfsnav_actor_test_"), path = dir / "actor.pbtxt";
  std::ofstream(path) << ConfigText(domain);
  const std::filesystem::path log = dir / "actor.log";
  const pid_t child =
      testing::Spawn("cfsnav-actor", {"--config", path.string(), "--actor-id", "2", "--log-level", "info"}, log);
  ASSERT_GT(child, 0);
  // With no learner reading, the actor holds its first batch (a write would be dropped): 2 s
  // after it runs, the first batch a reader gets is still seq 0.
  ASSERT_TRUE(testing::WaitFor([&] { return testing::ReadFile(log).find("holding batch 0") != std::string::npos; },
                               std::chrono::seconds(60)))
      << testing::ReadFile(log);
  std::this_thread::sleep_for(std::chrono::seconds(2));
  auto cfg = LoadConfigFile(path.string());
  ASSERT_TRUE(cfg.ok()) << cfg.status().message();
  auto connection = dds::Connection::Open(cfg->transport(), "test");
  ASSERT_TRUE(connection.ok()) << connection.status().message();
  auto transitions = dds::Subscriber<dds::TransitionBatchMsg>::Create(connection->get());
  auto status = dds::Subscriber<dds::ActorStatusMsg>::Create(connection->get());
  auto policy_writer = dds::Publisher<dds::PolicyMsg>::Create(connection->get());
  ASSERT_TRUE(transitions.ok() && status.ok() && policy_writer.ok());

  // The learner's policy: same architecture, its own weights.
  policy::Policy learner_policy(policy::PolicySpecFromConfig(*cfg));
  learner_policy.Init(123);
  std::vector<float> flat;
  nn::FlattenValues(learner_policy.Parameters(), &flat);
  const dds::LearnerIncarnation first = dds::LearnerIncarnation::Draw();
  ASSERT_TRUE((*policy_writer)
                  ->Write(dds::PackPolicy(first, 4, 40, learner_policy.fingerprint() ^ 1, flat))
                  .ok());  // another architecture
  ASSERT_TRUE((*policy_writer)->Write(dds::PackPolicy(first, 5, 50, learner_policy.fingerprint(), flat)).ok());

  // The learner's checks, bounds from this config included: what the real actor sends passes them.
  const dds::BatchExpectation expect{
      {.frames = 2, .height = 32, .width = 32, .depth_bits = 8}, 1000, 3, obs::TransitionBounds::FromConfig(*cfg)};
  int batches = 0, invalid = 0, episode_starts = 0, with_policy = 0, refused_version = 0, forged_version = 0,
      restarted_version = 0;
  uint64_t last_seq = 0, first_seq = 1;
  bool in_order = true;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while ((batches < 30 || with_policy < 5) && std::chrono::steady_clock::now() < deadline) {
    auto n = (*transitions)->Take(500ms, 16, [&](const dds::TransitionBatchMsg& b) {
      if (batches == 0) first_seq = b.seq;
      invalid += dds::CheckTransitions(b, expect) != dds::Rejection::kNone;
      in_order = in_order && (batches == 0 || b.seq == last_seq + 1);
      last_seq = b.seq;
      with_policy += b.policy_version == 5;
      refused_version += b.policy_version == 4;
      for (const auto& step : b.steps) episode_starts += step.episode_start;
      EXPECT_EQ(b.actor_id, 2u);
      ++batches;
    });
    ASSERT_TRUE(n.ok() || n.status().code() == StatusCode::kDeadlineExceeded) << n.status().message();
  }
  uint64_t status_version = 0, status_steps = 0;
  for (int tries = 0; tries < 40 && status_version != 5; ++tries) {
    // Keep taking transitions: a full reader blocks the actor (backpressure), status included.
    (void)(*transitions)->Take(10ms, 16, [](const dds::TransitionBatchMsg&) {});
    auto n = (*status)->Take(250ms, 4, [&](const dds::ActorStatusMsg& s) {
      status_version = s.policy_version;
      status_steps = s.env_steps;
      EXPECT_EQ(s.actor_id, 2u);
    });
  }
  // One forged message far ahead is refused; a restarted learner (a later incarnation, its
  // version resumed below 5) is followed; a learner that started before the first is not.
  ASSERT_TRUE(
      (*policy_writer)->Write(dds::PackPolicy(first, uint64_t{1} << 63, 60, learner_policy.fingerprint(), flat)).ok());
  const auto take_statuses_for = [&](std::chrono::milliseconds span,
                                     const std::function<void(const dds::ActorStatusMsg&)>& f) {
    const auto end = std::chrono::steady_clock::now() + span;
    while (std::chrono::steady_clock::now() < end) {
      (void)(*transitions)->Take(10ms, 16, [&](const dds::TransitionBatchMsg& b) {
        forged_version += b.policy_version == (uint64_t{1} << 63);
        restarted_version += b.policy_version == 3;
      });
      (void)(*status)->Take(50ms, 4, f);
    }
  };
  take_statuses_for(3s, [](const dds::ActorStatusMsg&) {});
  const dds::LearnerIncarnation restarted{first.id + 1, first.started_unix_ns + 1000000000};
  ASSERT_TRUE((*policy_writer)->Write(dds::PackPolicy(restarted, 3, 30, learner_policy.fingerprint(), flat)).ok());
  uint64_t status_incarnation = 0, incarnation_version = 0;
  const auto record = [&](const dds::ActorStatusMsg& s) {
    status_incarnation = s.policy_incarnation;
    incarnation_version = s.policy_version;
  };
  for (int tries = 0; tries < 20 && status_incarnation != restarted.id; ++tries) take_statuses_for(500ms, record);
  const dds::LearnerIncarnation older{first.id + 2, first.started_unix_ns - 1000000000};
  ASSERT_TRUE((*policy_writer)->Write(dds::PackPolicy(older, 9, 90, learner_policy.fingerprint(), flat)).ok());
  take_statuses_for(3s, record);

  ::kill(child, SIGTERM);
  const int exit_code = testing::WaitExit(child, std::chrono::seconds(60));
  const std::string actor_log = testing::ReadFile(log);
  std::filesystem::remove_all(dir);

  EXPECT_GE(batches, 30);
  EXPECT_EQ(invalid, 0);
  EXPECT_EQ(first_seq, 0u);  // nothing sent before a reader was there
  EXPECT_TRUE(in_order);
  EXPECT_GT(episode_starts, 0);
  EXPECT_GE(with_policy, 5);      // it acts with version 5 ...
  EXPECT_EQ(refused_version, 0);  // ... and never with the other architecture's 4
  EXPECT_EQ(status_version, 5u);
  EXPECT_GT(status_steps, 0u);
  EXPECT_EQ(forged_version, 0);
  EXPECT_NE(actor_log.find("versions ahead of the one in use (5)"), std::string::npos) << actor_log;
  EXPECT_GT(restarted_version, 0);
  EXPECT_EQ(status_incarnation, restarted.id);  // still the restarted one after the older learner's 9
  EXPECT_EQ(incarnation_version, 3u);           // (its refusal is not logged: one such line per 10 s)
  EXPECT_EQ(exit_code, 0) << actor_log;
}

}  // namespace
}  // namespace cfsnav
