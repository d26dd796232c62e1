#include "common/dds/wire.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::dds {
namespace {

TEST(PolicyWireTest, APackedPolicyPassesItsChecks) {
  const std::vector<float> data = {0.5f, -1.25f, 3.0f};
  EXPECT_TRUE(CheckPolicy(PackPolicy(7, 700, 0xabc, data), 0xabc, 3, 6).ok());
}

TEST(PolicyWireTest, EachDefectIsRefusedWithItsReason) {
  std::vector<float> data = {0.5f, -1.25f, 3.0f};
  PolicyMsg msg = PackPolicy(7, 700, 0xabc, data);
  EXPECT_NE(CheckPolicy(msg, 0xdef, 3, 6).message().find("fingerprint"), std::string::npos);
  EXPECT_NE(CheckPolicy(msg, 0xabc, 4, 6).message().find("3 parameters, expected 4"), std::string::npos);
  EXPECT_EQ(CheckPolicy(msg, 0xabc, 3, 7).code(), StatusCode::kFailedPrecondition);  // not newer
  data[1] = 9.0f;                                                                    // corrupted after packing
  EXPECT_EQ(CheckPolicy(msg, 0xabc, 3, 6).code(), StatusCode::kDataLoss);
  data[1] = -1.25f;
  msg.schema_version = kSchemaVersion + 1;
  EXPECT_NE(CheckPolicy(msg, 0xabc, 3, 6).message().find("schema version " + std::to_string(kSchemaVersion + 1)),
            std::string::npos);
  msg.schema_version = kSchemaVersion;
  msg.data = {};
  EXPECT_FALSE(CheckPolicy(msg, 0xabc, 3, 6).ok());
}

TEST(PolicyWireTest, ANonFiniteParameterIsRefusedEvenWithAValidCrc) {
  for (const float bad : {std::nanf(""), INFINITY, -INFINITY}) {
    const std::vector<float> data = {0.5f, bad, 3.0f};
    const Status s = CheckPolicy(PackPolicy(7, 700, 0xabc, data), 0xabc, 3, 6);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find("parameter 1 is not finite"), std::string::npos) << s.message();
  }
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
    expect_ = {{.frames = 1, .height = 4, .width = 5, .depth_bits = 8}, 100};
  }
  std::vector<uint8_t> frame_;
  std::vector<UavStepMsg> steps_;
  TransitionBatchMsg batch_;
  BatchExpectation expect_;
};

TEST_F(TransitionWireTest, AWellFormedBatchPasses) { EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kNone); }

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
  std::vector<UavStepMsg> many(101, steps_[0]);
  batch_.steps = many;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kOversized);
}

}  // namespace
}  // namespace cfsnav::dds
