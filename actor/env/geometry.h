// The one description of everything solid in a world: a list of primitives. The Bullet world
// (collisions, ray-cast camera) and the EGL renderer both build from it, so what collides is
// what is seen. Value types; thread-compatible.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace cfsnav::actor::env {

enum class PrimitiveKind {
  kBox,              // size = full extents (x, y, z)
  kSphere,           // size.x = diameter
  kCylinder,         // vertical; size.x = diameter, size.z = height
  kTriangularPrism,  // vertical, equilateral cross-section; size.x = side, size.z = height
  kCone,             // vertical, apex up; size.x = base diameter, size.z = height
};

// What a primitive is for, and what touching it means: kSolid (obstacles, scenery) and kGround
// are seen and collided with; kBoundary only collides (the invisible walls and ceiling of the
// flight volume: touching one is leaving the arena).
enum class PrimitiveRole { kSolid, kGround, kBoundary };

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kBox;
  PrimitiveRole role = PrimitiveRole::kSolid;
  // Centre of the bounding box (for a prism: the centroid of its cross-section, mid-height).
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  double yaw = 0;  // rotation about z, radians

  // Radius of the bounding circle of the footprint (in x-y), for placement clearance.
  double FootprintRadius() const;
  // Distance from p to the primitive's bounding cylinder surface (<= 0 inside); conservative.
  double ClearanceTo(const Eigen::Vector3d& p) const;
};

using Geometry = std::vector<Primitive>;

}  // namespace cfsnav::actor::env
