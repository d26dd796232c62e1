#include "actor/plot/scene_plot.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace cfsnav::plot {
namespace {

constexpr int kPixelsPerMetre = 40;
constexpr double kMargin = 1.0;  // metres around the arena

// The two world axes a view shows (horizontal, vertical) and their extents.
struct Axes {
  int h, v;
  double h_lo, h_hi, v_lo, v_hi;
};

Axes AxesFor(View view, const sim::ArenaSize& a) {
  switch (view) {
    case View::kTop: return {0, 1, -0.5 * a.x - kMargin, 0.5 * a.x + kMargin, -0.5 * a.y - kMargin, 0.5 * a.y + kMargin};
    case View::kFront: return {1, 2, -0.5 * a.y - kMargin, 0.5 * a.y + kMargin, -kMargin, a.z + kMargin};
    case View::kSide: return {0, 2, -0.5 * a.x - kMargin, 0.5 * a.x + kMargin, -kMargin, a.z + kMargin};
  }
  return {0, 1, 0, 1, 0, 1};
}

cv::Point ToPixel(const Axes& ax, double h, double v) {
  return {static_cast<int>(std::lround((h - ax.h_lo) * kPixelsPerMetre)),
          static_cast<int>(std::lround((ax.v_hi - v) * kPixelsPerMetre))};
}

void DrawPrimitive(cv::Mat* img, const Axes& ax, View view, const sim::Primitive& p) {
  const cv::Scalar fill(150, 150, 150), edge(60, 60, 60);
  const bool round_top = p.kind == sim::PrimitiveKind::kSphere || p.kind == sim::PrimitiveKind::kCylinder ||
                         p.kind == sim::PrimitiveKind::kCone;
  std::vector<cv::Point> outline;
  if (view == View::kTop && (p.kind == sim::PrimitiveKind::kBox || p.kind == sim::PrimitiveKind::kTriangularPrism)) {
    const bool box = p.kind == sim::PrimitiveKind::kBox;
    const int corners = box ? 4 : 3;
    for (int k = 0; k < corners; ++k) {
      double x, y;
      if (box) {
        x = (k == 1 || k == 2 ? 0.5 : -0.5) * p.size.x();
        y = (k >= 2 ? 0.5 : -0.5) * p.size.y();
      } else {
        const double a = M_PI / 2 + k * 2 * M_PI / 3, r = p.size.x() / std::sqrt(3.0);
        x = r * std::cos(a);
        y = r * std::sin(a);
      }
      outline.push_back(ToPixel(ax, p.center.x() + std::cos(p.yaw) * x - std::sin(p.yaw) * y,
                                p.center.y() + std::sin(p.yaw) * x + std::cos(p.yaw) * y));
    }
  } else if (view == View::kTop && round_top) {
    const cv::Point c = ToPixel(ax, p.center.x(), p.center.y());
    const int r = static_cast<int>(0.5 * p.size.x() * kPixelsPerMetre);
    cv::circle(*img, c, r, fill, cv::FILLED, cv::LINE_AA);
    cv::circle(*img, c, r, edge, 1, cv::LINE_AA);
    return;
  } else if (p.kind == sim::PrimitiveKind::kSphere) {
    const cv::Point c = ToPixel(ax, p.center[ax.h], p.center[ax.v]);
    const int r = static_cast<int>(0.5 * p.size.x() * kPixelsPerMetre);
    cv::circle(*img, c, r, fill, cv::FILLED, cv::LINE_AA);
    cv::circle(*img, c, r, edge, 1, cv::LINE_AA);
    return;
  } else {
    // Side views: the bounding silhouette (a cone narrows to its apex).
    const double half = p.FootprintRadius(), lo = p.center.z() - 0.5 * p.size.z(), hi = p.center.z() + 0.5 * p.size.z();
    const double c = p.center[ax.h];
    if (p.kind == sim::PrimitiveKind::kCone) {
      outline = {ToPixel(ax, c - half, lo), ToPixel(ax, c + half, lo), ToPixel(ax, c, hi)};
    } else {
      outline = {ToPixel(ax, c - half, lo), ToPixel(ax, c + half, lo), ToPixel(ax, c + half, hi), ToPixel(ax, c - half, hi)};
    }
  }
  cv::fillConvexPoly(*img, outline, fill, cv::LINE_AA);
  cv::polylines(*img, outline, true, edge, 1, cv::LINE_AA);
}

}  // namespace

Status WriteSceneView(const SceneDrawing& s, View view, const std::string& path) {
  const Axes ax = AxesFor(view, s.arena);
  cv::Mat img(static_cast<int>((ax.v_hi - ax.v_lo) * kPixelsPerMetre), static_cast<int>((ax.h_hi - ax.h_lo) * kPixelsPerMetre),
              CV_8UC3, cv::Scalar(255, 255, 255));
  // The flight volume.
  const double lo[3] = {-0.5 * s.arena.x, -0.5 * s.arena.y, 0.0}, hi[3] = {0.5 * s.arena.x, 0.5 * s.arena.y, s.arena.z};
  cv::rectangle(img, ToPixel(ax, lo[ax.h], hi[ax.v]), ToPixel(ax, hi[ax.h], lo[ax.v]), cv::Scalar(200, 160, 0), 2);
  for (const auto& p : s.obstacles) DrawPrimitive(&img, ax, view, p);
  for (std::size_t i = 0; i < s.starts.size(); ++i) {
    const cv::Point a = ToPixel(ax, s.starts[i][ax.h], s.starts[i][ax.v]);
    const cv::Point b = ToPixel(ax, s.goals[i][ax.h], s.goals[i][ax.v]);
    cv::line(img, a, b, cv::Scalar(180, 180, 180), 1, cv::LINE_AA);
    cv::circle(img, a, 6, cv::Scalar(40, 170, 40), cv::FILLED, cv::LINE_AA);
    cv::circle(img, b, 7, cv::Scalar(30, 30, 220), 2, cv::LINE_AA);
    cv::putText(img, std::to_string(i), a + cv::Point(8, -6), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  const char* names[] = {"top (x right, y up)", "front (y right, z up)", "side (x right, z up)"};
  cv::putText(img, names[static_cast<int>(view)], {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (!cv::imwrite(path, img)) return InvalidArgument(path + ": cannot write PNG");
  return Status::Ok();
}

Status WriteDepthGrid(const std::vector<float>& depth, int uavs, const sim::CameraModel& camera, const std::string& path) {
  constexpr int kScale = 4, kColumns = 4, kGap = 6;
  const int w = camera.width * kScale, h = camera.height * kScale;
  const int cols = std::min(kColumns, uavs), rows = (uavs + kColumns - 1) / kColumns;
  cv::Mat grid(rows * (h + kGap) + kGap, cols * (w + kGap) + kGap, CV_8UC1, cv::Scalar(255));
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  for (int i = 0; i < uavs; ++i) {
    cv::Mat img(camera.height, camera.width, CV_8UC1);
    for (std::size_t p = 0; p < pixels; ++p) {
      img.data[p] = static_cast<uint8_t>(std::lround(255.0f * (1.0f - std::clamp(depth[i * pixels + p], 0.0f, 1.0f))));
    }
    cv::Mat big;
    cv::resize(img, big, {w, h}, 0, 0, cv::INTER_NEAREST);
    const int x = kGap + (i % kColumns) * (w + kGap), y = kGap + (i / kColumns) * (h + kGap);
    big.copyTo(grid(cv::Rect(x, y, w, h)));
    cv::putText(grid, std::to_string(i), {x + 4, y + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255), 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path, grid)) return InvalidArgument(path + ": cannot write PNG");
  return Status::Ok();
}

}  // namespace cfsnav::plot
