// The quadrotor body: a hub, four arms on the diagonals and four rotor discs at their tips,
// as boxes and vertical cylinders (the primitives Bullet and the renderer already share). The
// one description of the shape: Bullet builds a compound of these parts, the renderer a mesh of
// them, for the UAVs themselves and for the `uav` obstacle. Pure functions; thread-safe.
#pragma once

#include "actor/env/geometry.h"

namespace cfsnav::actor::env {

// Height of the body per metre of span (0.5 m across: 0.15 m tall).
inline constexpr double kQuadrotorHeightPerSpan = 0.3;

// A quadrotor primitive of `span` metres centred at `centre`, heading `yaw`.
Primitive Quadrotor(const Eigen::Vector3d& centre, double span, double yaw, PrimitiveRole role);

// The parts of `body` (kind kQuadrotor; size.x == size.y), placed in the world: 1 hub, 4 arms
// (boxes), 4 rotor discs (cylinders), each inside body's bounding box.
Geometry QuadrotorParts(const Primitive& body);

}  // namespace cfsnav::actor::env
