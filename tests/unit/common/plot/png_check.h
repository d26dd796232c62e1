// What the chart tests check of a PNG: it decodes, has the figure's size, and every panel's
// cell holds drawn pixels besides the white background. For tests only.
#pragma once

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/plot/chart.h"

namespace cfsnav::plot {

inline void ExpectPanelsDrawn(const std::filesystem::path& png, const Figure& f) {
  const cv::Mat img = cv::imread(png.string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty()) << png;
  const int columns = std::max(1, std::min(f.columns, static_cast<int>(f.panels.size())));
  const int rows = (static_cast<int>(f.panels.size()) + columns - 1) / columns;
  const int top = f.title.empty() ? 0 : 30;
  EXPECT_EQ(img.cols, columns * f.panel_width);
  EXPECT_EQ(img.rows, rows * f.panel_height + top);
  for (std::size_t k = 0; k < f.panels.size(); ++k) {
    const int r = static_cast<int>(k) / columns, c = static_cast<int>(k) % columns;
    const cv::Mat cell = img(cv::Rect(c * f.panel_width, top + r * f.panel_height, f.panel_width, f.panel_height));
    EXPECT_GT(cv::countNonZero(cell < 200), 500) << "panel " << k << " (" << f.panels[k].title << ") looks empty";
  }
}

}  // namespace cfsnav::plot
