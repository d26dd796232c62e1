#include "common/plot/curves_plot.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/unit/common/plot/png_check.h"

namespace cfsnav::plot {
namespace {

namespace fs = std::filesystem;

fs::path Temp(const std::string& name) {
  return fs::temp_directory_path() / ("cfsnav_curves_plot_" + std::to_string(::getpid()) + "_" + name);
}

// A run whose critic loss spans four decades and whose two masks close as it trains.
RunLog TrainedRun(const std::string& name, double offset) {
  RunLog run{name, {}};
  for (int u = 10; u <= 300; u += 10) {
    metrics::MetricsRecord r;
    r.Set("update", u);
    r.Set("wall_time", 6.0 * u + offset);
    r.Set("critic_loss", 1000.0 / (u * u / 100.0));
    r.Set("success_rate", u / 300.0);
    r.Set("cfs_zero_fraction_latent", 0.5 + u / 1000.0);
    r.Set("cfs_zero_fraction_hidden1", 0.4);
    run.records.push_back(r);
  }
  return run;
}

const Panel& Titled(const Figure& f, const std::string& title) {
  for (const Panel& p : f.panels) {
    if (p.title == title) return p;
  }
  ADD_FAILURE() << "no panel " << title;
  return f.panels.front();
}

TEST(CurvesPlotTest, RunsAreNamedByTheirDirectoryAndItsParentWhereTwoShareAName) {
  EXPECT_EQ(RunNames({"runs/qs-cfs", "runs/qs-sac/"}), (std::vector<std::string>{"qs-cfs", "qs-sac"}));
  EXPECT_EQ(RunNames({"study/runs/fp32/seed1", "study/runs/bf16/seed1", "x/seed2"}),
            (std::vector<std::string>{"fp32/seed1", "bf16/seed1", "x/seed2"}));
  EXPECT_EQ(RunNames({"seed1", "./seed1"}), (std::vector<std::string>{"seed1", "seed1"}));
}

TEST(CurvesPlotTest, RunsAreOverlaidRawUnderSmoothedWithALogAxisForLossesSpanningDecades) {
  const Figure f =
      TrainingFigure({TrainedRun("cfs", 0), TrainedRun("baseline", 100)}, {.smoothing = 0.6, .wall_time = false});
  const Panel& loss = Titled(f, "critic loss");
  EXPECT_TRUE(loss.y.log);
  ASSERT_EQ(loss.lines.size(), 4u);  // per run: raw (faint) and smoothed
  EXPECT_TRUE(loss.lines[0].faint);
  EXPECT_EQ(loss.lines[1].name, "cfs");
  EXPECT_EQ(loss.lines[3].name, "baseline");
  EXPECT_NE(loss.lines[1].color, loss.lines[3].color);
  EXPECT_EQ(loss.x.label, "updates");
  const Panel& success = Titled(f, "success rate (recent episodes)");
  EXPECT_FALSE(success.y.log);
  EXPECT_DOUBLE_EQ(success.lines[0].y.back(), 100);  // a fraction shown as %
  const Figure raw = TrainingFigure({TrainedRun("cfs", 0)}, {.smoothing = 0, .wall_time = true});
  const Panel& minutes = Titled(raw, "critic loss");
  ASSERT_EQ(minutes.lines.size(), 1u);                // no smoothing: the series alone
  EXPECT_DOUBLE_EQ(minutes.lines[0].x.front(), 1.0);  // 60 s
  EXPECT_EQ(minutes.x.label, "wall time (min)");
}

TEST(CurvesPlotTest, TheMaskFigureShowsEveryMaskInPercent) {
  const Figure f = MaskFigure({TrainedRun("cfs", 0)}, {});
  ASSERT_EQ(f.panels.size(), 1u);
  const Panel& p = f.panels[0];
  EXPECT_TRUE(p.y.fixed);
  EXPECT_EQ(p.y.hi, 100);
  std::vector<std::string> names;
  for (const LineSeries& l : p.lines) {
    if (!l.faint) names.push_back(l.name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"latent", "hidden1"}));
}

TEST(CurvesPlotTest, TheTrainingFigureIsDrawnWithEveryPanelFilled) {
  const Figure f = TrainingFigure({TrainedRun("cfs", 0), TrainedRun("baseline", 100)}, {});
  const fs::path png = Temp("curves.png");
  ASSERT_TRUE(WriteFigure(f, png.string()).ok());
  Figure drawn = f;  // panels without data ("no data") still hold their axes and label
  ExpectPanelsDrawn(png, drawn);
  fs::remove(png);
  fs::remove(png.string() + ".gp");
}

}  // namespace
}  // namespace cfsnav::plot
