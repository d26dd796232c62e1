// Low-poly unit meshes of the primitive kinds (triangle lists of positions), matching Bullet's
// shapes of the same kind when scaled by a primitive's size and placed at its centre: box
// [-0.5, 0.5]^3; sphere of diameter 1; cylinder and cone of diameter 1 and height 1 centred
// (cone apex at +0.5); triangular prism of side 1 and height 1; the quadrotor of span 1 and
// height 1 (its parts' meshes, quadrotor.h). Curved ones are polygons whose vertices lie
// just outside the true surface and whose faces' middles just inside, the radial error split
// evenly (+-1.7 % of the radius at 12 segments, +-0.43 % at 24; a sphere's faces +-2.7 % and
// +-0.86 %), so that they agree with Bullet's exact shapes within the depth sweep's tolerance
// (depth_sweep.h). Pure functions; thread-safe.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "actor/env/geometry.h"

namespace cfsnav::actor::env::render {

// Levels of detail of curved shapes: kFine (24 segments) for large ones, kCoarse (12) for those
// whose footprint radius is at most kCoarseMaxRadius, where a 12-sided polygon stays within
// 0.017 r (2.6 cm) of the true surface; cones and spheres always kFine. Boxes and prisms are
// exact at both levels.
enum class Detail { kFine = 0, kCoarse = 1 };
inline constexpr double kCoarseMaxRadius = 1.5;
Detail DetailFor(const env::Primitive& p);

// x, y, z per vertex, three vertices per triangle (empty for kTerrain, which has no unit mesh).
std::vector<float> UnitMesh(env::PrimitiveKind kind, Detail detail = Detail::kFine);

// Where p's unit mesh goes: scaled by its size, turned by its yaw, moved to its centre.
Eigen::Matrix4f ModelMatrix(const env::Primitive& p);

}  // namespace cfsnav::actor::env::render
