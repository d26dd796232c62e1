#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "common/plot/curves_plot.h"

namespace cfsnav::plot {
namespace {

namespace fs = std::filesystem;

fs::path Temp(const std::string& name) {
  return fs::temp_directory_path() / ("cfsnav_curves_plot_" + std::to_string(::getpid()) + "_" + name);
}

TEST(CurvesPlotTest, ReadsTopLevelNumbersSkipsBrokenLinesAndDraws) {
  const fs::path log = Temp("metrics.jsonl");
  std::ofstream(log)
      << "{\"update\":10,\"critic_loss\":1.5,\"per_actor\":{\"0\":{\"env_steps\":7}},\"cfs_zero_fraction_latent\":0.2}"
         "\n"
      << "{\"update\":20,\"critic_loss\":0.5,\"cfs_zero_fraction_latent\":0.4,\"cfs_zero_fraction_hidden1\":0.1}\n"
      << "{\"update\":30,\"critic_lo\n";  // cut by a crash
  int skipped = 0;
  auto columns = ReadMetricsLog(log.string(), &skipped);
  ASSERT_TRUE(columns.ok()) << columns.status().message();
  EXPECT_EQ(skipped, 1);
  ASSERT_EQ(columns->at("critic_loss").size(), 2u);
  EXPECT_EQ(columns->at("critic_loss")[1], std::make_pair(20.0, 0.5));
  EXPECT_EQ(columns->count("env_steps"), 0u);  // nested: not a curve
  EXPECT_EQ(columns->at("cfs_zero_fraction_hidden1").size(), 1u);
  const fs::path png = Temp("curves.png");
  ASSERT_TRUE(WriteCurves(*columns, TrainingPanels(), "run", png.string()).ok());
  EXPECT_FALSE(cv::imread(png.string()).empty());
  EXPECT_EQ(ReadMetricsLog("/nonexistent/metrics.jsonl").status().code(), StatusCode::kNotFound);
  std::ofstream(log) << "not json\n";
  EXPECT_EQ(ReadMetricsLog(log.string()).status().code(), StatusCode::kInvalidArgument);
  fs::remove(log);
  fs::remove(png);
}

// Two panels make an image two panels wide: its right-hand quarter is drawn on, not blank.
TEST(CurvesPlotTest, FewerPanelsThanARowHoldsLeaveNoEmptyColumn) {
  const MetricsColumns columns = {{"a", {{0, 1}, {12000, 2}}}, {"b", {{0, 3}, {12000, 1}}}};
  const fs::path png = Temp("two.png");
  ASSERT_TRUE(WriteCurves(columns, {{"a", {"a"}}, {"b", {"b"}}}, "two", png.string()).ok());
  const cv::Mat img = cv::imread(png.string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty());
  const cv::Mat right_quarter = img(cv::Rect(img.cols * 3 / 4, 0, img.cols / 4, img.rows));
  EXPECT_GT(cv::countNonZero(right_quarter < 128), 0);
  fs::remove(png);
}

}  // namespace
}  // namespace cfsnav::plot
