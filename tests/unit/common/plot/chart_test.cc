#include "common/plot/chart.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "tests/unit/common/plot/png_check.h"

namespace cfsnav::plot {
namespace {

namespace fs = std::filesystem;

Panel Lines() {
  Panel p;
  p.title = "critic loss";
  p.x.label = "updates";
  p.y.label = "loss";
  p.lines.push_back({"raw", {0, 10, 20, 30}, {4, 90, 2, 1}, true, false, 0});
  p.lines.push_back({"run \"a\"", {0, 10, 20, 30}, {4, 3, 2, 1}, false, false, 0});
  p.bands.push_back({"95 %", {0, 10, 20, 30}, {3, 2, 1, 0.5}, {5, 4, 3, 1.5}, 1});
  return p;
}

Panel Bars() {
  Panel p;
  p.title = "success";
  p.y.label = "success (%)";
  p.categories = {"playground", "forest"};
  p.bars.push_back({"CFS", {90, 80}, {85, 70}, {95, 88}, 0});
  p.bars.push_back({"SAC+RAE", {88, 60}, {80, 50}, {93, 70}, 1});
  p.markers.push_back({"CFS (paper)", {94.1, 86.8}, 0});
  return p;
}

TEST(ChartTest, TicksAreWholeStepsOfOneTwoOrFive) {
  const Ticks t = LinearTicks(0.3, 9.2);
  EXPECT_DOUBLE_EQ(t.step, 2);
  EXPECT_DOUBLE_EQ(t.lo, 0);
  EXPECT_DOUBLE_EQ(t.hi, 10);
  const Ticks u = LinearTicks(0, 12000);
  EXPECT_DOUBLE_EQ(u.step, 5000);
  EXPECT_DOUBLE_EQ(u.hi, 15000);
  const Ticks flat = LinearTicks(3, 3);  // one value: a range around it
  EXPECT_LT(flat.lo, 3);
  EXPECT_GT(flat.hi, 3);
  const Ticks d = DecadeTicks(0.03, 250);
  EXPECT_DOUBLE_EQ(d.lo, 0.01);
  EXPECT_DOUBLE_EQ(d.hi, 1000);
}

// The script states what the chart shows: names, ranges and ticks chosen here.
TEST(ChartTest, TheScriptNamesTheSeriesAndStatesRangesAndTicks) {
  Figure f{"figure", {Lines(), Bars()}, 2, 400, 300};
  const auto script = GnuplotScript(f, "/tmp/x.png");
  ASSERT_TRUE(script.ok()) << script.status().message();
  const std::string& s = *script;
  EXPECT_NE(s.find("set terminal pngcairo size 800,330"), std::string::npos) << s;
  EXPECT_NE(s.find("set multiplot layout 1,2 title \"figure\""), std::string::npos);
  EXPECT_NE(s.find("title \"run \\\"a\\\"\""), std::string::npos);  // the legend, quoted
  EXPECT_EQ(s.find("title \"raw\""), std::string::npos);            // a faint series has none
  // The range follows the solid line and the band (0.5 .. 5), not the faint spike to 90.
  EXPECT_NE(s.find("set yrange [0:5]"), std::string::npos) << s;
  EXPECT_NE(s.find("set xrange [0:30]"), std::string::npos);
  EXPECT_NE(s.find("set xtics 0, 10, 30"), std::string::npos);
  EXPECT_NE(s.find("set xtics (\"playground\" 0, \"forest\" 1)"), std::string::npos);
  EXPECT_NE(s.find("with yerrorbars"), std::string::npos);
  EXPECT_NE(s.find("title \"CFS (paper)\""), std::string::npos);
  EXPECT_NE(s.find("set yrange [0:100]"), std::string::npos);  // bars start at 0; whiskers to 95
  EXPECT_NE(GnuplotScript(f, "/tmp/x.svg")->find("set terminal svg size 800,330"), std::string::npos);
}

// Nothing is drawn over the data: the keys sit below the panels, and category names that would
// run into each other are slanted (short ones stay level).
TEST(ChartTest, KeysSitBelowThePanelsAndLongCategoryNamesAreSlanted) {
  Panel wide = Bars();
  wide.categories = {"Playground (training)", "Snow mountain", "Forest", "Grassland"};
  for (BarSeries& b : wide.bars) b.value = b.low = b.high = {90, 80, 70, 60};
  wide.markers.clear();
  Figure f{"figure", {Lines(), Bars(), wide}, 3, 400, 300};
  const auto script = GnuplotScript(f, "/tmp/x.png");
  ASSERT_TRUE(script.ok()) << script.status().message();
  const std::string& s = *script;
  const auto count = [&](const std::string& what) {
    int n = 0;
    for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("set key "), 3) << s;
  EXPECT_EQ(count("set key below horizontal"), 3) << s;
  EXPECT_EQ(s.find("opaque"), std::string::npos) << s;
  EXPECT_NE(s.find("\"forest\" 1)\n"), std::string::npos) << s;
  EXPECT_NE(s.find("\"Grassland\" 3) rotate by -25\n"), std::string::npos) << s;
}

TEST(ChartTest, ALogAxisTakesWholeDecades) {
  Panel p = Lines();
  p.y.log = true;
  const auto script = GnuplotScript({"", {p}, 1, 400, 300}, "/tmp/x.png");
  ASSERT_TRUE(script.ok());
  EXPECT_NE(script->find("set logscale y 10"), std::string::npos);
  EXPECT_NE(script->find("set yrange [0.1:10]"), std::string::npos) << *script;
}

TEST(ChartTest, MismatchedSeriesAreRefusedNamingThem) {
  Panel p;
  p.lines.push_back({"short", {0, 1, 2}, {1, 2}, false, false, 0});
  const auto script = GnuplotScript({"", {p}, 1, 400, 300}, "/tmp/x.png");
  EXPECT_EQ(script.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(script.status().message().find("\"short\""), std::string::npos);
  EXPECT_EQ(GnuplotScript({"empty", {}, 1, 400, 300}, "/tmp/x.png").status().code(), StatusCode::kInvalidArgument);
}

TEST(ChartTest, AHeatmapOffItsGridIsRefused) {
  Figure f;
  Panel p;
  p.heatmap = Heatmap{{0, 10, 30}, {0, 1}, {{1, 0, 1}, {0, 1, 0}}, "mask m", 0, 1};
  f.panels.push_back(p);
  const auto uneven = GnuplotScript(f, "out.png");
  EXPECT_EQ(uneven.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(uneven.status().message().find("not evenly spaced at 10, 30"), std::string::npos);
  f.panels[0].heatmap->x = {0, 10, 20};
  f.panels[0].heatmap->z[1].pop_back();
  EXPECT_NE(GnuplotScript(f, "out.png").status().message().find("2 values where 3 were expected"), std::string::npos);
  f.panels[0].heatmap->z[1].push_back(0);
  const auto script = GnuplotScript(f, "out.png");
  ASSERT_TRUE(script.ok()) << script.status().message();
  EXPECT_NE(script->find("set xrange [-5:25]"), std::string::npos) << *script;  // whole cells
  EXPECT_NE(script->find("with image"), std::string::npos);
}

TEST(ChartTest, APngOfTheFigureSizeWithSomethingDrawnInEveryPanel) {
  const fs::path png = fs::temp_directory_path() / ("cfsnav_chart_" + std::to_string(::getpid()) + ".png");
  Panel empty;
  empty.title = "nothing yet";
  const Figure f{"three panels", {Lines(), Bars(), empty}, 2, 400, 300};
  ASSERT_TRUE(WriteFigure(f, png.string()).ok());
  ExpectPanelsDrawn(png, f);
  EXPECT_TRUE(fs::exists(png.string() + ".gp"));
  const fs::path svg = png.string() + ".svg";
  ASSERT_TRUE(WriteFigure(f, svg.string()).ok());
  EXPECT_GT(fs::file_size(svg), 1000u);
  for (const fs::path& p : {png, fs::path(png.string() + ".gp"), svg, fs::path(svg.string() + ".gp")}) fs::remove(p);
  EXPECT_FALSE(WriteFigure(f, "/nonexistent/dir/x.png").ok());
}

}  // namespace
}  // namespace cfsnav::plot
