#include "common/plot/mask_image.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/unit/common/plot/png_check.h"

namespace cfsnav::plot {
namespace {

namespace fs = std::filesystem;

fs::path Temp(const std::string& name) {
  return fs::temp_directory_path() / ("cfsnav_mask_image_" + std::to_string(::getpid()) + "_" + name);
}

// A latent mask of 4 channels: channel 0 closes at update 300, channel 3 opens at 200.
metrics::MaskSnapshot At(int64_t update) {
  return {update, {{"latent", {update < 300 ? 1.0 : 0.0, 1, 0, update >= 200 ? 1.0 : 0.0}}, {"hidden1", {0, 1}}}};
}

TEST(MaskImageTest, ChannelsByUpdatesOnTheLogsGridWithGapsBlankAndResumedLinesReplacing) {
  MaskRun run{"cfs", {}};
  for (int64_t u : {100, 200, 300, 500}) run.snapshots.push_back(At(u));  // 400 lost in a crash
  metrics::MaskSnapshot resumed = At(300);
  resumed.masks[0].value[1] = 0.5;  // the resumed learner's line for 300
  run.snapshots.push_back(resumed);
  const Figure f = MaskImageFigure({run});
  ASSERT_EQ(f.panels.size(), 2u);
  EXPECT_EQ(f.panels[0].title, "cfs: latent mask (4 channels)");
  EXPECT_EQ(f.panels[1].title, "cfs: hidden1 mask (2 channels)");
  ASSERT_TRUE(f.panels[0].heatmap.has_value());
  const Heatmap& h = *f.panels[0].heatmap;
  EXPECT_EQ(h.x, (std::vector<double>{100, 200, 300, 400, 500}));
  EXPECT_EQ(h.y, (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(h.z[0][0], 1);
  EXPECT_EQ(h.z[0][2], 0);    // channel 0 closed at 300
  EXPECT_EQ(h.z[1][2], 0.5);  // the newest line of 300
  EXPECT_EQ(h.z[3][0], 0);    // channel 3 opened at 200
  EXPECT_EQ(h.z[3][1], 1);
  EXPECT_TRUE(std::isnan(h.z[0][3]));  // no line at 400

  const fs::path png = Temp("mask_image.png");
  ASSERT_TRUE(WriteFigure(f, png.string()).ok());
  ExpectPanelsDrawn(png, f);
  std::ifstream script(png.string() + ".gp");
  const std::string text((std::istreambuf_iterator<char>(script)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("with image"), std::string::npos);
  EXPECT_NE(text.find("set cbrange [0:1]"), std::string::npos);
  fs::remove(png);
  fs::remove(png.string() + ".gp");
}

TEST(MaskImageTest, AVeryLongRunIsDrawnWithEveryNthColumn) {
  MaskRun run{"long", {}};
  for (int64_t u = 10; u <= 25000; u += 10) run.snapshots.push_back(At(u));
  const Figure f = MaskImageFigure({run});
  const Heatmap& h = *f.panels[0].heatmap;
  EXPECT_LE(h.x.size(), kMaxColumns);
  EXPECT_GE(h.x.size(), kMaxColumns / 2);
  EXPECT_EQ(h.x.front(), 10);
  EXPECT_DOUBLE_EQ(h.x[1] - h.x[0], 30);  // 2500 lines: every 3rd
}

TEST(MaskImageTest, ReadsTheLogAndSkipsLinesThatAreNotMaskLines) {
  const fs::path log = Temp("cfs_masks.jsonl");
  std::ofstream(log) << metrics::MaskRecord(At(100)).ToJson() << "\n"
                     << "{\"update\":200,\"critic_loss\":1}\n"
                     << metrics::MaskRecord(At(300)).ToJson() << "\n"
                     << "{\"update\":400,\"laten\n";  // cut by a crash
  int skipped = 0;
  const auto snapshots = ReadMaskLog(log.string(), &skipped);
  ASSERT_TRUE(snapshots.ok()) << snapshots.status().message();
  EXPECT_EQ(skipped, 2);
  ASSERT_EQ(snapshots->size(), 2u);
  EXPECT_EQ((*snapshots)[1].update, 300);
  std::ofstream(log) << "{\"update\":200,\"critic_loss\":1}\n";
  EXPECT_EQ(ReadMaskLog(log.string()).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadMaskLog("/nonexistent/cfs_masks.jsonl").status().code(), StatusCode::kNotFound);
  fs::remove(log);
}

}  // namespace
}  // namespace cfsnav::plot
