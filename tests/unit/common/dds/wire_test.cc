#include "common/dds/wire.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::dds {
namespace {

TEST(PolicyWireTest, APackedPolicyPassesItsChecks) {
  const std::vector<float> data = {0.5f, -1.25f, 3.0f};
  cfsnav_msg_PolicyParameters msg;
  PackPolicy(7, 700, 0xabc, data, &msg);
  EXPECT_TRUE(CheckPolicy(msg, 0xabc, 3, 6).ok());
}

TEST(PolicyWireTest, EachDefectIsRefusedWithItsReason) {
  std::vector<float> data = {0.5f, -1.25f, 3.0f};
  cfsnav_msg_PolicyParameters msg;
  PackPolicy(7, 700, 0xabc, data, &msg);
  EXPECT_NE(CheckPolicy(msg, 0xdef, 3, 6).message().find("fingerprint"), std::string::npos);
  EXPECT_NE(CheckPolicy(msg, 0xabc, 4, 6).message().find("3 parameters, expected 4"), std::string::npos);
  EXPECT_EQ(CheckPolicy(msg, 0xabc, 3, 7).code(), StatusCode::kFailedPrecondition);  // not newer
  data[1] = 9.0f;  // corrupted after packing
  EXPECT_EQ(CheckPolicy(msg, 0xabc, 3, 6).code(), StatusCode::kDataLoss);
  data[1] = -1.25f;
  msg.schema_version = 2;
  EXPECT_NE(CheckPolicy(msg, 0xabc, 3, 6).message().find("schema version 2"), std::string::npos);
  msg.schema_version = kSchemaVersion;
  msg.data._buffer = nullptr;
  EXPECT_FALSE(CheckPolicy(msg, 0xabc, 3, 6).ok());
}

class TransitionWireTest : public ::testing::Test {
 protected:
  void SetUp() override {
    frame_.assign(4 * 5, 7);
    steps_.resize(3);
    for (auto& s : steps_) {
      s = cfsnav_msg_UavStep{};
      s.next_frame._length = s.next_frame._maximum = static_cast<uint32_t>(frame_.size());
      s.next_frame._buffer = frame_.data();
      s.action[0] = 0.5f;
    }
    batch_ = cfsnav_msg_TransitionBatch{};
    batch_.schema_version = kSchemaVersion;
    batch_.height = 4;
    batch_.width = 5;
    batch_.depth_bits = 8;
    batch_.steps._length = batch_.steps._maximum = 3;
    batch_.steps._buffer = steps_.data();
    expect_ = {4, 5, 8, 100};
  }
  std::vector<uint8_t> frame_;
  std::vector<cfsnav_msg_UavStep> steps_;
  cfsnav_msg_TransitionBatch batch_;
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
  steps_[1].next_frame._length = 3;  // short frame
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kShape);
  steps_[1].next_frame._length = 20;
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
  batch_.steps._length = 101;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kOversized);
  batch_.steps._length = 3;
  batch_.steps._buffer = nullptr;
  EXPECT_EQ(CheckTransitions(batch_, expect_), Rejection::kShape);
}

TEST(FrameWireTest, SixteenBitFramesAreLittleEndian) {
  std::vector<uint8_t> bytes = {0x34, 0x12, 0xff, 0xff};
  dds_sequence_octet seq{};
  seq._length = seq._maximum = 4;
  seq._buffer = bytes.data();
  std::vector<uint16_t> out;
  DecodeFrame(seq, 16, &out);
  EXPECT_EQ(out, (std::vector<uint16_t>{0x1234, 0xffff}));
  DecodeFrame(seq, 8, &out);
  EXPECT_EQ(out, (std::vector<uint16_t>{0x34, 0x12, 0xff, 0xff}));
}

}  // namespace
}  // namespace cfsnav::dds
