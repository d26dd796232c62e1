#include "common/obs/observation_record.h"

#include <gtest/gtest.h>

namespace cfsnav::obs {
namespace {

Recording Small() {
  Recording r;
  r.header = {.frames = 2,
              .height = 3,
              .width = 4,
              .episode = 5,
              .episode_seed = 77,
              .horizontal_fov_deg = 90,
              .min_range = 0.2,
              .max_range = 20};
  for (int i = 0; i < 3; ++i) {
    RecordedStep s;
    s.step = i;
    s.uav = 2 - i;
    for (int k = 0; k < r.header.depth_size(); ++k) s.depth_m.push_back(0.5f * k + i);
    s.goal = {1.0f * i, 2, 3};
    s.velocity = {0.1f, 0.2f, -0.3f};
    s.command = {1.5f, -0.5f, 0.25f};
    r.steps.push_back(s);
  }
  return r;
}

TEST(ObservationRecordTest, WhatIsWrittenReadsBack) {
  const Recording r = Small();
  auto back = ParseRecording(RecordingBytes(r), "e.obs");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->header.episode_seed, 77u);
  EXPECT_EQ(back->header.max_range, 20);
  ASSERT_EQ(back->steps.size(), 3u);
  EXPECT_EQ(back->steps[2].uav, 0);
  EXPECT_EQ(back->steps[1].depth_m, r.steps[1].depth_m);
  EXPECT_EQ(back->steps[2].goal, r.steps[2].goal);
  EXPECT_EQ(back->steps[0].command, r.steps[0].command);
}

TEST(ObservationRecordTest, DamageIsRefusedWithWhatIsWrong) {
  const std::string bytes = RecordingBytes(Small());
  const auto refused = [](const std::string& b, const std::string& what) {
    const auto r = ParseRecording(b, "e.obs");
    ASSERT_FALSE(r.ok()) << what;
    EXPECT_NE(r.status().message().find(what), std::string::npos) << r.status().message();
  };
  refused("XXXXXXXX" + bytes.substr(8), "magic");
  refused(bytes.substr(0, 20), "truncated header");
  refused(bytes.substr(0, bytes.size() - 3), "record 2 is truncated");
  Recording wide = Small();
  wide.header.width = 0;
  refused(RecordingBytes(wide), "width is 0");
  Recording far = Small();
  far.header.min_range = 30;
  refused(RecordingBytes(far), "min_range is not below max_range");
}

}  // namespace
}  // namespace cfsnav::obs
