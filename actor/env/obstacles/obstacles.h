// Obstacles inside the arena: one ObstacleShape per kind (cube, sphere, triangle, cylinder; a
// file each), and PlaceObstacles(), which draws every configured obstacle clear of the starts,
// the goals and each other. Pure functions of their seed; thread-safe.
#pragma once

#include <memory>
#include <random>
#include <vector>

#include "actor/env/geometry.h"
#include "actor/env/scenes/scene.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

class ObstacleShape {
 public:
  virtual ~ObstacleShape() = default;
  // A primitive of this shape with its size drawn from spec, standing at (x, y) (height drawn
  // as the shape needs), inside the arena.
  virtual Primitive Make(const config::ObstacleSpec& spec, double x, double y, const ArenaSize& arena,
                         std::mt19937_64* rng) const = 0;
};

std::unique_ptr<ObstacleShape> MakeObstacleShape(config::ObstacleSpec::Shape shape);

// Every obstacle of env.obstacles, uniformly placed in the arena, at least `clearance` (plus
// the UAV radius) from every start and goal and not overlapping the others. Fails with a clear
// error when the arena cannot hold them after many draws.
Expected<Geometry> PlaceObstacles(const config::EnvConfig& env, const ArenaSize& arena, double uav_radius,
                                  const std::vector<Eigen::Vector3d>& keep_clear, std::mt19937_64* rng);

}  // namespace cfsnav::actor::env
