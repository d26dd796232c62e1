// The one description of everything solid in a world: a list of primitives. The Bullet world
// (collisions, ray-cast camera) and the EGL renderer both build from it, so what collides is
// what is seen. Value types; thread-compatible.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "actor/env/terrain.h"

namespace cfsnav::actor::env {

enum class PrimitiveKind {
  kBox,              // size = full extents (x, y, z)
  kSphere,           // size.x = diameter
  kCylinder,         // vertical; size.x = diameter, size.z = height
  kTriangularPrism,  // vertical, equilateral cross-section; size.x = side, size.z = height
  kCone,             // vertical, apex up; size.x = base diameter, size.z = height
  kQuadrotor,        // a hub, 4 arms and 4 rotor discs (quadrotor.h); size.x = size.y = span, size.z = height
  kTerrain,          // the height field `terrain` (center and size: its bounding box); no unit mesh
};

// What a primitive is, for the outcome of touching it (an obstacle collision, a scenery
// collision, ground contact). All three are seen and collided with. The flight volume's
// bounds are no primitive: leaving them is checked geometrically (swarm_env.h).
enum class PrimitiveRole { kObstacle, kScenery, kGround };

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kBox;
  PrimitiveRole role = PrimitiveRole::kObstacle;
  // Centre of the bounding box (for a prism: the centroid of its cross-section, mid-height).
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();
  double yaw = 0;                          // rotation about z, radians
  std::shared_ptr<const Terrain> terrain;  // kTerrain only

  // Radius of the bounding circle of the footprint (in x-y), for placement clearance.
  double FootprintRadius() const;
  // Distance from p to the primitive's bounding cylinder surface (<= 0 inside); conservative.
  // For terrain: the height of p above the surface.
  double ClearanceTo(const Eigen::Vector3d& p) const;
};

using Geometry = std::vector<Primitive>;

}  // namespace cfsnav::actor::env
