#include "actor/env/quadrotor.h"

#include <cmath>
#include <numbers>

namespace cfsnav::actor::env {

Primitive Quadrotor(const Eigen::Vector3d& centre, double span, double yaw, PrimitiveRole role) {
  return {PrimitiveKind::kQuadrotor, role, centre, {span, span, kQuadrotorHeightPerSpan * span}, yaw};
}

Geometry QuadrotorParts(const Primitive& body) {
  // In units of the body's span (x, y) and height (z), around its centre: the hub from -0.4 to
  // 0.2 of the height, arms from -0.1 to 0.2 reaching 0.41 of the span out, rotor discs from
  // 0.2 to 0.5 resting on them (no gap for a grazing ray to slip through), their rims inside
  // the bounding box (0.3 + 0.19 along a diagonal).
  const double span = body.size.x(), height = body.size.z();
  const double c = std::cos(body.yaw), s = std::sin(body.yaw);
  const auto place = [&](double x, double y, double z) {
    return Eigen::Vector3d(body.center.x() + span * (c * x - s * y), body.center.y() + span * (s * x + c * y),
                           body.center.z() + height * z);
  };
  Geometry parts;
  parts.push_back(
      {PrimitiveKind::kBox, body.role, place(0, 0, -0.1), {0.28 * span, 0.28 * span, 0.6 * height}, body.yaw});
  for (int k = 0; k < 4; ++k) {
    const double a = std::numbers::pi / 4 + k * std::numbers::pi / 2;
    parts.push_back({PrimitiveKind::kBox,
                     body.role,
                     place(0.2 * std::cos(a), 0.2 * std::sin(a), 0.05),
                     {0.42 * span, 0.07 * span, 0.3 * height},
                     body.yaw + a});
    parts.push_back({PrimitiveKind::kCylinder,
                     body.role,
                     place(0.3 * std::cos(a), 0.3 * std::sin(a), 0.35),
                     {0.38 * span, 0.38 * span, 0.3 * height},
                     0});
  }
  return parts;
}

}  // namespace cfsnav::actor::env
