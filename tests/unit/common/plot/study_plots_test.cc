#include "common/plot/study_plots.h"

#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::plot {
namespace {

TEST(StudyPlotsTest, TheMeanOverSeedsIsTakenWhereEverySeedHasAPoint) {
  const SeedCurves cfs{"CFS", {{{0, 1}, {10, 2}, {20, 3}}, {{0, 3}, {10, 4}}}};
  const Panel p = MeanOverSeedsPanel("success", {"updates"}, {"success (%)"}, {cfs});
  ASSERT_EQ(p.lines.size(), 1u);
  EXPECT_EQ(p.lines[0].x, (std::vector<double>{0, 10}));  // x = 20: one seed only
  EXPECT_EQ(p.lines[0].y, (std::vector<double>{2, 3}));
  ASSERT_EQ(p.bands.size(), 1u);
  EXPECT_NEAR(p.bands[0].high[0] - 2, 12.7062 * std::sqrt(2.0) / std::sqrt(2.0), 1e-4);  // sd sqrt 2, t(1)
  EXPECT_EQ(p.bands[0].name, "CFS 95 % (2 seeds)");
}

TEST(StudyPlotsTest, BarsAreMeansWithWhiskersAndThePapersMarkers) {
  const std::vector<std::string> scenes = {"playground", "forest"};
  const CategoryIntervals cfs{
      "CFS",
      {stats::RateWithInterval({{0.90, 80}, {0.94, 80}, {0.92, 80}}), stats::MeanWithInterval({0.80, 0.84})},
      {94.1, 86.8}};
  const CategoryIntervals base{"SAC+RAE", {stats::MeanWithInterval({88}), stats::MeanWithInterval({60, 62})}, {}};
  const Panel p = GroupedBarsPanel("Table I", {"success (%)"}, scenes, {cfs, base});
  EXPECT_EQ(p.categories, scenes);
  ASSERT_EQ(p.bars.size(), 2u);
  EXPECT_DOUBLE_EQ(p.bars[0].value[0], 0.92);
  EXPECT_DOUBLE_EQ(p.bars[0].value[1], 0.82);
  EXPECT_LT(p.bars[0].low[0], 0.92);  // the whiskers are the intervals given
  EXPECT_EQ(p.bars[0].high[0], cfs.per_category[0].high);
  EXPECT_DOUBLE_EQ(p.bars[1].low[0], 88);  // one seed: no whisker
  ASSERT_EQ(p.markers.size(), 1u);         // only CFS gives the paper's values
  EXPECT_EQ(p.markers[0].value, (std::vector<double>{94.1, 86.8}));
  EXPECT_EQ(p.markers[0].bar_series, 0);
}

}  // namespace
}  // namespace cfsnav::plot
