#include "actor/env/geometry.h"

#include <algorithm>
#include <cmath>

namespace cfsnav::actor::env {

double Primitive::FootprintRadius() const {
  switch (kind) {
    case PrimitiveKind::kBox:
      return 0.5 * std::hypot(size.x(), size.y());
    case PrimitiveKind::kTriangularPrism:
      return size.x() / std::sqrt(3.0);  // circumradius
    case PrimitiveKind::kSphere:
    case PrimitiveKind::kCylinder:
    case PrimitiveKind::kCone:
    case PrimitiveKind::kQuadrotor:
      return 0.5 * size.x();
    case PrimitiveKind::kTerrain:
      return 0.5 * std::hypot(size.x(), size.y());
  }
  return 0.5 * size.x();
}

double Primitive::ClearanceTo(const Eigen::Vector3d& p) const {
  if (kind == PrimitiveKind::kTerrain) return p.z() - terrain->HeightAt(p.x(), p.y());
  const double radial = std::hypot(p.x() - center.x(), p.y() - center.y()) - FootprintRadius();
  const double vertical = std::abs(p.z() - center.z()) - 0.5 * size.z();
  if (radial <= 0 && vertical <= 0) return std::max(radial, vertical);
  return std::hypot(std::max(radial, 0.0), std::max(vertical, 0.0));
}

}  // namespace cfsnav::actor::env
