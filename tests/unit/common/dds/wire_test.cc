#include "common/dds/wire.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/dds/topics.h"

namespace cfsnav::dds {
namespace {

constexpr LearnerIncarnation kLearner{0x1234, 1'000'000'000'000'000'000};

TEST(PolicyWireTest, APackedPolicyPassesItsChecks) {
  const std::vector<float> data = {0.5f, -1.25f, 3.0f};
  const PolicyMsg msg = PackPolicy(kLearner, 7, 700, 0xabc, data);
  EXPECT_TRUE(CheckPolicy(msg, 0xabc, 3).ok());
  EXPECT_EQ(msg.incarnation, 0x1234u);
  EXPECT_EQ(msg.incarnation_started_unix_ns, kLearner.started_unix_ns);
}

TEST(PolicyWireTest, EachDefectIsRefusedWithItsReason) {
  std::vector<float> data = {0.5f, -1.25f, 3.0f};
  PolicyMsg msg = PackPolicy(kLearner, 7, 700, 0xabc, data);
  EXPECT_NE(CheckPolicy(msg, 0xdef, 3).message().find("fingerprint"), std::string::npos);
  EXPECT_NE(CheckPolicy(msg, 0xabc, 4).message().find("3 parameters, expected 4"), std::string::npos);
  data[1] = 9.0f;  // corrupted after packing
  EXPECT_EQ(CheckPolicy(msg, 0xabc, 3).code(), StatusCode::kDataLoss);
  data[1] = -1.25f;
  msg.schema_version = kSchemaVersion + 1;
  EXPECT_NE(CheckPolicy(msg, 0xabc, 3).message().find("schema version " + std::to_string(kSchemaVersion + 1)),
            std::string::npos);
  msg.schema_version = kSchemaVersion;
  msg.data = {};
  EXPECT_FALSE(CheckPolicy(msg, 0xabc, 3).ok());
}

TEST(PolicyWireTest, ANonFiniteParameterIsRefusedEvenWithAValidCrc) {
  for (const float bad : {std::nanf(""), INFINITY, -INFINITY}) {
    const std::vector<float> data = {0.5f, bad, 3.0f};
    const Status s = CheckPolicy(PackPolicy(kLearner, 7, 700, 0xabc, data), 0xabc, 3);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find("parameter 1 is not finite"), std::string::npos) << s.message();
  }
}

class PolicySuccessionTest : public ::testing::Test {
 protected:
  static constexpr int64_t kSecond = 1'000'000'000;
  // An actor acting on kLearner's version 50, taken at `taken_`.
  PolicyInUse in_use_{kLearner, 50, kLearner.started_unix_ns + 100 * kSecond};
  Status Check(LearnerIncarnation from, uint64_t version, double seconds_after_taken) const {
    PolicyMsg msg;
    msg.incarnation = from.id;
    msg.incarnation_started_unix_ns = from.started_unix_ns;
    msg.version = version;
    return CheckPolicySuccession(msg, in_use_, /*max_versions_per_s=*/100,
                                 in_use_.taken_unix_ns + static_cast<int64_t>(seconds_after_taken * kSecond));
  }
};

TEST_F(PolicySuccessionTest, TheFirstPolicyIsTakenAtAnyVersion) {
  in_use_.incarnation = {};  // none yet; taken_unix_ns stays the clock the check reads
  in_use_.version = 0;
  EXPECT_TRUE(Check(kLearner, 1, 0).ok());
  EXPECT_TRUE(Check(kLearner, uint64_t{1} << 40, 0).ok());
}

TEST_F(PolicySuccessionTest, TheSameLearnerMovesForwardWithinTheBound) {
  EXPECT_TRUE(Check(kLearner, 51, 0.1).ok());
  EXPECT_EQ(Check(kLearner, 50, 0.1).code(), StatusCode::kFailedPrecondition);  // a repeat
  EXPECT_EQ(Check(kLearner, 49, 0.1).code(), StatusCode::kFailedPrecondition);
  // Never less than 10 s worth: 100 versions/s x 10 s.
  EXPECT_TRUE(Check(kLearner, 50 + 1000, 0.1).ok());
  const Status far = Check(kLearner, 50 + 1001, 0.1);
  EXPECT_EQ(far.code(), StatusCode::kOutOfRange);
  EXPECT_NE(far.message().find("1001 versions ahead of the one in use (50), more than 1000"), std::string::npos)
      << far.message();
  // An actor cut off for an hour takes what the learner reached meanwhile.
  EXPECT_TRUE(Check(kLearner, 50 + 360000, 3600).ok());
  EXPECT_EQ(Check(kLearner, uint64_t{1} << 63, 3600).code(), StatusCode::kOutOfRange);  // one forged message
}

TEST_F(PolicySuccessionTest, ARestartedLearnerIsTakenAtALowerVersionAndAnOlderOneIsNot) {
  const LearnerIncarnation restarted{0x5678, kLearner.started_unix_ns + 200 * kSecond};
  EXPECT_TRUE(Check(restarted, 3, 100).ok());  // resumed from a checkpoint below 50
  const LearnerIncarnation older{0x9abc, kLearner.started_unix_ns - kSecond};
  const Status s = Check(older, 60, 1);
  EXPECT_EQ(s.code(), StatusCode::kOutOfRange);
  EXPECT_NE(s.message().find("started before the one in use (0000000000001234)"), std::string::npos) << s.message();
}

TEST_F(PolicySuccessionTest, ALearnerStartingFarInTheFutureOrWithoutAnIncarnationIsRefused) {
  const int64_t now = in_use_.taken_unix_ns;
  const LearnerIncarnation skewed{0x5678, now + 299 * kSecond}, future{0x5679, now + 301 * kSecond};
  EXPECT_TRUE(Check(skewed, 1, 0).ok());  // clock offsets between hosts
  const Status s = Check(future, 1, 0);
  EXPECT_EQ(s.code(), StatusCode::kOutOfRange);
  EXPECT_NE(s.message().find("started 301 s ahead of this host's clock (at most 300 s)"), std::string::npos)
      << s.message();
  EXPECT_EQ(Check({0, now}, 60, 0).code(), StatusCode::kInvalidArgument);
  const LearnerIncarnation extreme{0x567a, std::numeric_limits<int64_t>::max()};
  EXPECT_EQ(Check(extreme, 1, 0).code(), StatusCode::kOutOfRange);  // no overflow
}

TEST(LearnerIncarnationTest, EachDrawIsANewNonZeroIdStartedNow) {
  const int64_t before = UnixNanosNow();
  const LearnerIncarnation a = LearnerIncarnation::Draw(), b = LearnerIncarnation::Draw();
  EXPECT_NE(a.id, 0u);
  EXPECT_NE(a.id, b.id);
  EXPECT_GE(a.started_unix_ns, before);
  EXPECT_LE(a.started_unix_ns, UnixNanosNow());
  EXPECT_EQ(IncarnationName(0x1234), "0000000000001234");
}

TEST(ActorStatusWireTest, EachFieldOutOfItsRangeIsRefusedByName) {
  ActorStatusMsg ok;
  ok.host = "actor-3.cluster.local";
  ok.success_rate = 0.5;
  ok.policy_latency_ms = -3;  // another host's clock
  EXPECT_TRUE(CheckActorStatus(ok).ok());
  const auto refused = [&](auto change, const std::string& why) {
    ActorStatusMsg s = ok;
    change(&s);
    const Status status = CheckActorStatus(s);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument) << why;
    EXPECT_NE(status.message().find(why), std::string::npos) << status.message();
  };
  refused([](ActorStatusMsg* s) { s->spl = std::nan(""); }, "spl = nan is not in [0, 1]");
  refused(
      [](ActorStatusMsg* s) {
        s->ending_rate.back() = 1.5; /* the time-out */
      },
      "timeout_rate = 1.5 is not in [0, 1]");
  refused([](ActorStatusMsg* s) { s->steps_per_second = -1; }, "steps_per_second = -1");
  refused([](ActorStatusMsg* s) { s->episode_return = INFINITY; }, "episode_return = inf");
  refused([](ActorStatusMsg* s) { s->seconds.camera = -0.5; }, "seconds_camera = -0.5 is not in [0, 1e+12]");
  refused([](ActorStatusMsg* s) { s->seconds.held_back = std::nan(""); }, "seconds_held_back = nan");
  refused([](ActorStatusMsg* s) { s->host = std::string(254, 'a'); }, "host is 254 characters (at most 253)");
  refused([](ActorStatusMsg* s) { s->host = "bad\nhost"; }, "not printable ASCII");
  refused([](ActorStatusMsg* s) { s->schema_version = 7; }, "schema version 7");
  refused([](ActorStatusMsg* s) { s->episodes = kMaxStatusCount + 1; },
          "episodes = 9007199254740993 is more than 2^53");
}

class TransitionWireTest : public ::testing::Test {
 protected:
  void SetUp() override {
    frame_.assign(4 * 5, 7);
    steps_.resize(3);
    for (auto& s : steps_) {
      s = UavStepMsg{};
      s.next_frame = frame_;
      s.action[0] = 0.5f;
    }
    batch_.height = 4;
    batch_.width = 5;
    batch_.depth_bits = 8;
    batch_.steps = steps_;
    batch_.writer_partition = ActorPartition(0);  // actor 0's, as its reader saw it
    expect_ = {{.frames = 1, .height = 4, .width = 5, .depth_bits = 8},
               100,
               8,
               {.max_abs_reward = 60, .max_goal_distance = 30, .max_abs_velocity = {1.5, 0.5, 0.5}}};
  }
  std::vector<uint8_t> frame_;
  std::vector<UavStepMsg> steps_;
  TransitionBatchMsg batch_;
  BatchExpectation expect_;
};

TEST_F(TransitionWireTest, AWellFormedBatchPasses) { EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kNone); }

TEST_F(TransitionWireTest, ABatchFromAnotherActorsPartitionIsRefusedFirst) {
  batch_.writer_partition = ActorPartition(1);
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kIdentity);
  batch_.writer_partition = "";  // a writer in the default partition, or already gone
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kIdentity);
  batch_.actor_id = 1;
  batch_.writer_partition = "actor-1";
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kNone);
  batch_.schema_version = 9;  // before anything else
  batch_.actor_id = 2;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kIdentity);
}

TEST_F(TransitionWireTest, EveryKindOfMalformedBatchIsRefusedByReason) {
  batch_.schema_version = 9;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kSchemaVersion);
  batch_.schema_version = kSchemaVersion;
  batch_.width = 6;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kShape);
  batch_.width = 5;
  steps_[1].next_frame = std::span<const uint8_t>(frame_).first(3);  // short frame
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kShape);
  steps_[1].next_frame = frame_;
  steps_[2].episode_start = true;  // but no first frame
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kShape);
  steps_[2].episode_start = false;
  steps_[0].reward = std::nanf("");
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kNonFinite);
  steps_[0].reward = 0;
  steps_[0].next_vec[4] = INFINITY;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kNonFinite);
  steps_[0].next_vec[4] = 0;
  steps_[2].action[1] = 1.5f;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kActionBounds);
  steps_[2].action[1] = 0;
  steps_[1].uav = 8;  // the swarm has UAVs 0-7
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kShape);
  steps_[1].uav = 7;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kNone);
  // Finite but beyond what any step of the config can hold.
  steps_[0].reward = -60.5f;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kOutOfBounds);
  steps_[0].reward = -60;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kNone);
  steps_[2].next_vec = {20, 20, 11, 0, 0, 0};  // a goal 30.3 m away
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kOutOfBounds);
  steps_[2].next_vec = {20, 20, 0, -1.5f, 0.5f, -0.5f};  // every velocity at its bound
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kNone);
  steps_[2].next_vec[4] = 0.6f;  // climbing faster than the config allows
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kOutOfBounds);
  steps_[2].next_vec[4] = 0;
  steps_[2].episode_start = true;  // the first observation is held to the same bounds
  steps_[2].first_frame = frame_;
  steps_[2].first_vec = {0, 0, 0, 2, 0, 0};
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kOutOfBounds);
  steps_[2].first_vec[3] = 0;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kNone);
  std::vector<UavStepMsg> many(101, steps_[0]);
  batch_.steps = many;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kOversized);
}

}  // namespace
}  // namespace cfsnav::dds
