#include "common/metrics/episode_outcome.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

namespace cfsnav::metrics {
namespace {

TEST(EpisodeOutcomeTest, TheEndingsAreEveryOutcomeButRunningAndArriving) {
  std::set<Outcome> endings(kEndings.begin(), kEndings.end());
  EXPECT_EQ(static_cast<int>(endings.size()), kEndingCount);
  EXPECT_EQ(kEndingCount, kOutcomes - 2);
  EXPECT_FALSE(endings.contains(Outcome::kRunning));
  EXPECT_FALSE(endings.contains(Outcome::kArrived));
  EXPECT_EQ(EndingRateKey(Outcome::kUavCollision), "uav_collision_rate");
  EXPECT_EQ(EndingRateKey(Outcome::kTimeout), "timeout_rate");
  EXPECT_STREQ(OutcomeLabel(Outcome::kLeftVolume), "left the volume");
}

TEST(EpisodeOutcomeTest, NamesReadBackAndABadOneIsNamedWithTheChoices) {
  for (int k = 0; k < kOutcomes; ++k) {
    const auto o = static_cast<Outcome>(k);
    const Expected<Outcome> parsed = ParseOutcome(OutcomeName(o));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, o);
  }
  const Expected<Outcome> bad = ParseOutcome("crashed");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(),
            "outcome \"crashed\": not one of running, arrived, uav_collision, obstacle_collision, scenery_collision, "
            "ground_contact, left_volume, timeout");
}

}  // namespace
}  // namespace cfsnav::metrics
