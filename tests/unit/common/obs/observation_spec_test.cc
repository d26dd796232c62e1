#include "common/obs/observation_spec.h"

#include <vector>

#include <gtest/gtest.h>

namespace cfsnav::obs {
namespace {

TEST(ObservationSpecTest, FromConfigTakesTheCameraSectionDefaultsIncluded) {
  const ObservationSpec d = ObservationSpec::FromConfig(config::CameraConfig());
  EXPECT_EQ(d, (ObservationSpec{.frames = 4, .height = 84, .width = 84, .depth_bits = 8}));
  config::CameraConfig c;
  c.set_width(32);
  c.set_height(24);
  c.set_frame_stack(2);
  c.set_depth_bits(16);
  const ObservationSpec o = ObservationSpec::FromConfig(c);
  EXPECT_EQ(o.Pixels(), 32u * 24u);
  EXPECT_EQ(o.StackValues(), 2u * 32u * 24u);
  EXPECT_EQ(o.FrameBytes(), 2u * 32u * 24u);
  EXPECT_EQ(FrameBytes(24, 32, 8), 32u * 24u);
}

TEST(ObservationSpecTest, EightBitEncodingRoundsToTheNearestLevelAndClips) {
  const ObservationSpec o{.frames = 1, .height = 1, .width = 6, .depth_bits = 8};
  const std::vector<float> v = {0.0f, 0.5f, 1.0f, 1.2f, -0.1f, 0.001f};
  std::vector<uint8_t> bytes(o.FrameBytes());
  o.Encode(v, bytes);
  EXPECT_EQ(bytes, (std::vector<uint8_t>{0, 128, 255, 255, 0, 0}));
  std::vector<float> back(o.Pixels());
  o.Decode(bytes, back);
  EXPECT_FLOAT_EQ(back[1], 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(back[2], 1.0f);
}

TEST(ObservationSpecTest, SixteenBitEncodingIsLittleEndianAndDecodesWithinHalfALevel) {
  const ObservationSpec o{.frames = 1, .height = 2, .width = 2, .depth_bits = 16};
  const std::vector<float> v = {0.5f, 1.0f, 0.001f, 0.25f};
  std::vector<uint8_t> bytes(o.FrameBytes());
  ASSERT_EQ(bytes.size(), 8u);
  o.Encode(v, bytes);
  EXPECT_EQ(bytes[0], 0x00);  // 32768 = 0x8000, low byte first
  EXPECT_EQ(bytes[1], 0x80);
  EXPECT_EQ(bytes[2], 0xff);
  EXPECT_EQ(bytes[3], 0xff);
  EXPECT_EQ(bytes[4] | (bytes[5] << 8), 66);
  std::vector<float> back(o.Pixels());
  o.Decode(bytes, back);
  for (std::size_t p = 0; p < v.size(); ++p) EXPECT_NEAR(back[p], v[p], 0.5f / 65535.0f) << p;
}

}  // namespace
}  // namespace cfsnav::obs
