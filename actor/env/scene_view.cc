#include "actor/env/scene_view.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace cfsnav::actor::env {
namespace {

constexpr int kPixelsPerMetre = 40;
constexpr double kMargin = 3.5;  // metres around the arena: the edge band's scenery shows

// The two world axes a view shows (horizontal, vertical) and their extents.
struct Axes {
  int h, v;
  double h_lo, h_hi, v_lo, v_hi;
};

Axes AxesFor(View view, const ArenaSize& a) {
  switch (view) {
    case View::kTop:
      return {0, 1, -0.5 * a.x - kMargin, 0.5 * a.x + kMargin, -0.5 * a.y - kMargin, 0.5 * a.y + kMargin};
    case View::kFront:
      return {1, 2, -0.5 * a.y - kMargin, 0.5 * a.y + kMargin, -kMargin, a.z + kMargin};
    case View::kSide:
      return {0, 2, -0.5 * a.x - kMargin, 0.5 * a.x + kMargin, -kMargin, a.z + kMargin};
    case View::kPerspective:
      break;  // not orthographic: see Perspective
  }
  return {0, 1, 0, 1, 0, 1};
}

cv::Point ToPixel(const Axes& ax, double h, double v) {
  return {static_cast<int>(std::lround((h - ax.h_lo) * kPixelsPerMetre)),
          static_cast<int>(std::lround((ax.v_hi - v) * kPixelsPerMetre))};
}

// Scenery is drawn lighter than obstacles; ground and terrain are left out of these views.
bool Shown(const Primitive& p) { return p.role != PrimitiveRole::kGround; }

void DrawPrimitive(cv::Mat* img, const Axes& ax, View view, const Primitive& p) {
  const bool scenery = p.role == PrimitiveRole::kScenery;
  const cv::Scalar fill = scenery ? cv::Scalar(215, 225, 210) : cv::Scalar(150, 150, 150),
                   edge = scenery ? cv::Scalar(150, 165, 145) : cv::Scalar(60, 60, 60);
  const bool round_top = p.kind == PrimitiveKind::kSphere || p.kind == PrimitiveKind::kCylinder ||
                         p.kind == PrimitiveKind::kCone || p.kind == PrimitiveKind::kQuadrotor;
  std::vector<cv::Point> outline;
  if (view == View::kTop && (p.kind == PrimitiveKind::kBox || p.kind == PrimitiveKind::kTriangularPrism)) {
    const bool box = p.kind == PrimitiveKind::kBox;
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
  } else if (p.kind == PrimitiveKind::kSphere) {
    const cv::Point c = ToPixel(ax, p.center[ax.h], p.center[ax.v]);
    const int r = static_cast<int>(0.5 * p.size.x() * kPixelsPerMetre);
    cv::circle(*img, c, r, fill, cv::FILLED, cv::LINE_AA);
    cv::circle(*img, c, r, edge, 1, cv::LINE_AA);
    return;
  } else {
    // Side views: the bounding silhouette (a cone narrows to its apex).
    const double half = p.FootprintRadius(), lo = p.center.z() - 0.5 * p.size.z(), hi = p.center.z() + 0.5 * p.size.z();
    const double c = p.center[ax.h];
    if (p.kind == PrimitiveKind::kCone) {
      outline = {ToPixel(ax, c - half, lo), ToPixel(ax, c + half, lo), ToPixel(ax, c, hi)};
    } else {
      outline = {ToPixel(ax, c - half, lo), ToPixel(ax, c + half, lo), ToPixel(ax, c + half, hi),
                 ToPixel(ax, c - half, hi)};
    }
  }
  cv::fillConvexPoly(*img, outline, fill, cv::LINE_AA);
  cv::polylines(*img, outline, true, edge, 1, cv::LINE_AA);
}

// A pinhole camera looking at the arena from a front-left corner above it, scaled to fit the
// arena's corners into the image.
class Perspective {
 public:
  Perspective(const ArenaSize& a, int width, int height) : width_(width), height_(height) {
    const double reach = std::max(a.x, a.y);
    const Eigen::Vector3d eye(-0.8 * a.x, -1.25 * a.y, a.z + 0.7 * reach), target(0, 0, 0.25 * a.z);
    forward_ = (target - eye).normalized();
    right_ = forward_.cross(Eigen::Vector3d::UnitZ()).normalized();
    up_ = right_.cross(forward_);
    eye_ = eye;
    double lo_u = 1e9, hi_u = -1e9, lo_v = 1e9, hi_v = -1e9;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d c((k & 1 ? 0.5 : -0.5) * a.x, (k & 2 ? 0.5 : -0.5) * a.y, k & 4 ? a.z : 0.0);
      const Eigen::Vector2d p = Project(c);
      lo_u = std::min(lo_u, p.x()), hi_u = std::max(hi_u, p.x()), lo_v = std::min(lo_v, p.y()),
      hi_v = std::max(hi_v, p.y());
    }
    scale_ = 0.85 * std::min(width / (hi_u - lo_u), height / (hi_v - lo_v));
    offset_ = Eigen::Vector2d(0.5 * (lo_u + hi_u), 0.5 * (lo_v + hi_v));
  }
  // Whether w lies well in front of the eye (points behind it do not project).
  bool InFront(const Eigen::Vector3d& w) const { return (w - eye_).dot(forward_) > 1.0; }
  cv::Point operator()(const Eigen::Vector3d& w) const {
    const Eigen::Vector2d p = (Project(w) - offset_) * scale_;
    return {static_cast<int>(std::lround(0.5 * width_ + p.x())), static_cast<int>(std::lround(0.5 * height_ - p.y()))};
  }

 private:
  Eigen::Vector2d Project(const Eigen::Vector3d& w) const {
    const Eigen::Vector3d d = w - eye_;
    const double depth = std::max(1e-3, d.dot(forward_));
    return {d.dot(right_) / depth, d.dot(up_) / depth};
  }
  int width_, height_;
  Eigen::Vector3d eye_, forward_, right_, up_;
  double scale_ = 1;
  Eigen::Vector2d offset_;
};

// A primitive as a wireframe: rings at its bottom and top (a cone's top is its apex, a
// sphere gets its equator and two meridians), boxes and prisms by their corners.
void DrawWireframe(cv::Mat* img, const Perspective& cam, const Primitive& p) {
  const bool scenery = p.role == PrimitiveRole::kScenery;
  const cv::Scalar edge = scenery ? cv::Scalar(150, 175, 140) : cv::Scalar(90, 90, 90);
  // Scenery in plain lines: hundreds of them anti-aliased make a PNG of half a megabyte.
  const int line_type = scenery ? cv::LINE_8 : cv::LINE_AA;
  const double lo = p.center.z() - 0.5 * p.size.z(), hi = p.center.z() + 0.5 * p.size.z();
  std::vector<Eigen::Vector2d> footprint;  // x-y offsets around the centre
  if (p.kind == PrimitiveKind::kBox) {
    for (int k = 0; k < 4; ++k)
      footprint.emplace_back((k == 1 || k == 2 ? 0.5 : -0.5) * p.size.x(), (k >= 2 ? 0.5 : -0.5) * p.size.y());
  } else if (p.kind == PrimitiveKind::kTriangularPrism) {
    for (int k = 0; k < 3; ++k) {
      const double a = M_PI / 2 + k * 2 * M_PI / 3, r = p.size.x() / std::sqrt(3.0);
      footprint.emplace_back(r * std::cos(a), r * std::sin(a));
    }
  } else {
    for (int k = 0; k < 16; ++k)
      footprint.emplace_back(0.5 * p.size.x() * std::cos(k * M_PI / 8), 0.5 * p.size.x() * std::sin(k * M_PI / 8));
  }
  const auto at = [&](const Eigen::Vector2d& f, double z) {
    const double c = std::cos(p.yaw), s = std::sin(p.yaw);
    return cam(Eigen::Vector3d(p.center.x() + c * f.x() - s * f.y(), p.center.y() + s * f.x() + c * f.y(), z));
  };
  if (p.kind == PrimitiveKind::kSphere) {
    const double r = 0.5 * p.size.x();
    for (int plane = 0; plane < 3; ++plane) {
      std::vector<cv::Point> ring;
      for (int k = 0; k < 24; ++k) {
        const double a = k * M_PI / 12, u = r * std::cos(a), v = r * std::sin(a);
        const Eigen::Vector3d d = plane == 0   ? Eigen::Vector3d(u, v, 0)
                                  : plane == 1 ? Eigen::Vector3d(u, 0, v)
                                               : Eigen::Vector3d(0, u, v);
        ring.push_back(cam(p.center + d));
      }
      cv::polylines(*img, ring, true, edge, 1, line_type);
    }
    return;
  }
  std::vector<cv::Point> bottom, top;
  for (const auto& f : footprint) {
    bottom.push_back(at(f, lo));
    top.push_back(p.kind == PrimitiveKind::kCone ? cam(Eigen::Vector3d(p.center.x(), p.center.y(), hi)) : at(f, hi));
  }
  cv::polylines(*img, bottom, true, edge, 1, line_type);
  if (p.kind != PrimitiveKind::kCone) cv::polylines(*img, top, true, edge, 1, line_type);
  const std::size_t stride = footprint.size() > 4 ? footprint.size() / 4 : 1;
  for (std::size_t k = 0; k < footprint.size(); k += stride) cv::line(*img, bottom[k], top[k], edge, 1, line_type);
}

// How far beyond the walls the perspective view draws scenery and terrain. Metres.
constexpr double kSceneryShown = 6.0;

// The terrain as lines along x and along y every metre, following its heights.
void DrawTerrainGrid(cv::Mat* img, const Perspective& cam, const Terrain& terrain, const ArenaSize& a) {
  const cv::Scalar line(200, 185, 160);
  const double hx = 0.5 * a.x + kSceneryShown, hy = 0.5 * a.y + kSceneryShown;
  for (int along_x = 0; along_x < 2; ++along_x) {
    const double half_across = along_x ? hy : hx, half_along = along_x ? hx : hy;
    for (double c = -half_across; c <= half_across + 1e-9; c += 1.0) {
      std::vector<cv::Point> polyline;
      const auto flush = [&] {
        if (polyline.size() > 1) cv::polylines(*img, polyline, false, line, 1, cv::LINE_8);
        polyline.clear();
      };
      for (double t = -half_along; t <= half_along + 1e-9; t += 0.5) {
        const double x = along_x ? t : c, y = along_x ? c : t;
        const Eigen::Vector3d w(x, y, terrain.HeightAt(x, y));
        if (!cam.InFront(w)) {
          flush();
          continue;
        }
        polyline.push_back(cam(w));
      }
      flush();
    }
  }
}

cv::Scalar UavColour(std::size_t i, std::size_t n) {
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(static_cast<double>(180 * i / std::max<std::size_t>(n, 1)), 220, 200)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return cv::Scalar(c[0], c[1], c[2]);
}

}  // namespace

const char* ViewName(View view) {
  switch (view) {
    case View::kTop:
      return "top";
    case View::kFront:
      return "front";
    case View::kSide:
      return "side";
    case View::kPerspective:
      return "perspective";
  }
  return "view";
}

Status WriteSceneView(const SceneDrawing& s, View view, const std::string& path) {
  cv::Mat img;
  std::function<cv::Point(const Eigen::Vector3d&)> to_pixel;
  if (view == View::kPerspective) {
    img = cv::Mat(720, 960, CV_8UC3, cv::Scalar(255, 255, 255));
    const Perspective cam(s.arena, img.cols, img.rows);
    to_pixel = cam;
    // The flight volume's edges.
    const ArenaSize& a = s.arena;
    for (int k = 0; k < 8; ++k) {
      for (int bit : {1, 2, 4}) {
        if ((k & bit) != 0) continue;
        const auto corner = [&](int c) {
          return Eigen::Vector3d((c & 1 ? 0.5 : -0.5) * a.x, (c & 2 ? 0.5 : -0.5) * a.y, c & 4 ? a.z : 0.0);
        };
        cv::line(img, cam(corner(k)), cam(corner(k | bit)), cv::Scalar(200, 160, 0), bit == 4 ? 1 : 2, cv::LINE_AA);
      }
    }
    for (const auto& p : s.background) {
      if (p.kind == PrimitiveKind::kTerrain) DrawTerrainGrid(&img, cam, *p.terrain, s.arena);
    }
    for (const auto& p : s.background) {
      if (Shown(p) && cam.InFront(p.center) && OutsideWalls(s.arena, p.center.x(), p.center.y()) < kSceneryShown) {
        DrawWireframe(&img, cam, p);
      }
    }
    for (const auto& p : s.obstacles) DrawWireframe(&img, cam, p);
  } else {
    const Axes ax = AxesFor(view, s.arena);
    img = cv::Mat(static_cast<int>((ax.v_hi - ax.v_lo) * kPixelsPerMetre),
                  static_cast<int>((ax.h_hi - ax.h_lo) * kPixelsPerMetre), CV_8UC3, cv::Scalar(255, 255, 255));
    to_pixel = [ax](const Eigen::Vector3d& w) { return ToPixel(ax, w[ax.h], w[ax.v]); };
    const double lo[3] = {-0.5 * s.arena.x, -0.5 * s.arena.y, 0.0},
                 hi[3] = {0.5 * s.arena.x, 0.5 * s.arena.y, s.arena.z};
    cv::rectangle(img, ToPixel(ax, lo[ax.h], hi[ax.v]), ToPixel(ax, hi[ax.h], lo[ax.v]), cv::Scalar(200, 160, 0), 2);
    for (const auto& p : s.background) {
      if (Shown(p) && OutsideWalls(s.arena, p.center.x(), p.center.y()) < kMargin) DrawPrimitive(&img, ax, view, p);
    }
    for (const auto& p : s.obstacles) DrawPrimitive(&img, ax, view, p);
  }
  const std::size_t n = s.starts.size();
  for (std::size_t i = 0; i < n; ++i) {
    const cv::Point a = to_pixel(s.starts[i]), b = to_pixel(s.goals[i]);
    if (i < s.paths.size() && !s.paths[i].empty()) {
      std::vector<cv::Point> line;
      for (const auto& p : s.paths[i]) line.push_back(to_pixel(p));
      cv::polylines(img, line, false, UavColour(i, n), 2, cv::LINE_AA);
      if (i < s.failed.size() && s.failed[i]) {
        const cv::Point c = line.back();
        cv::line(img, c + cv::Point(-8, -8), c + cv::Point(8, 8), cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
        cv::line(img, c + cv::Point(-8, 8), c + cv::Point(8, -8), cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
      }
    } else {
      cv::line(img, a, b, cv::Scalar(180, 180, 180), 1, cv::LINE_AA);
    }
    cv::circle(img, a, 6, cv::Scalar(40, 170, 40), cv::FILLED, cv::LINE_AA);
    cv::circle(img, b, 7, cv::Scalar(30, 30, 220), 2, cv::LINE_AA);
    cv::putText(img, std::to_string(i), a + cv::Point(8, -6), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  const char* names[] = {"top (x right, y up)", "front (y right, z up)", "side (x right, z up)", "perspective"};
  cv::putText(img, names[static_cast<int>(view)], {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  if (!s.title.empty()) {
    cv::putText(img, s.title, {8, 42}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path, img, {cv::IMWRITE_PNG_COMPRESSION, 9})) return InvalidArgument(path + ": cannot write PNG");
  return Status::Ok();
}

Status WriteDepthGrid(const std::vector<float>& depth, int images, const obs::CameraModel& camera,
                      const std::string& path, const std::vector<std::string>& labels) {
  if (!labels.empty() && static_cast<int>(labels.size()) != images) {
    return InvalidArgument(path + ": " + std::to_string(labels.size()) + " labels for " + std::to_string(images) +
                           " depth images");
  }
  constexpr int kScale = 4, kColumns = 4, kGap = 6;
  const int w = camera.width * kScale, h = camera.height * kScale;
  const int cols = std::min(kColumns, images), rows = (images + kColumns - 1) / kColumns;
  cv::Mat grid(rows * (h + kGap) + kGap, cols * (w + kGap) + kGap, CV_8UC1, cv::Scalar(255));
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  for (int i = 0; i < images; ++i) {
    cv::Mat img(camera.height, camera.width, CV_8UC1);
    for (std::size_t p = 0; p < pixels; ++p) {
      img.data[p] = static_cast<uint8_t>(std::lround(255.0f * (1.0f - std::clamp(depth[i * pixels + p], 0.0f, 1.0f))));
    }
    cv::Mat big;
    cv::resize(img, big, {w, h}, 0, 0, cv::INTER_NEAREST);
    const int x = kGap + (i % kColumns) * (w + kGap), y = kGap + (i / kColumns) * (h + kGap);
    big.copyTo(grid(cv::Rect(x, y, w, h)));
    cv::putText(grid, labels.empty() ? std::to_string(i) : labels[i], {x + 4, y + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(255), 1, cv::LINE_AA);
  }
  if (!cv::imwrite(path, grid, {cv::IMWRITE_PNG_COMPRESSION, 9})) return InvalidArgument(path + ": cannot write PNG");
  return Status::Ok();
}

}  // namespace cfsnav::actor::env
