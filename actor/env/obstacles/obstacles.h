// Obstacles inside the arena: one ObstacleShape per kind (cube, sphere, triangle, cylinder, uav;
// a file each), and PlaceObstacles(), which draws every configured obstacle clear of the starts,
// the goals and each other, uniformly or on the UAVs' paths (ObstacleSpec.placement), standing
// on (or floating above) the local ground. Pure functions of their seed; thread-safe.
#pragma once

#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "actor/env/geometry.h"
#include "actor/env/scenes/scene.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

// Where an obstacle goes: its centre's x, y and, for on-path placement, the altitude (above
// the ground) of the path there.
struct Spot {
  double x = 0, y = 0;
  std::optional<double> altitude;
};

class ObstacleShape {
 public:
  virtual ~ObstacleShape() = default;
  // A primitive of this shape with its size drawn from spec, at `at` (height drawn as the shape
  // needs), inside the arena above flat ground at z = 0.
  virtual Primitive Make(const config::ObstacleSpec& spec, const Spot& at, const ArenaSize& arena,
                         std::mt19937_64* rng) const = 0;
};

std::unique_ptr<ObstacleShape> MakeObstacleShape(config::ObstacleSpec::Shape shape);

// Every obstacle of env.obstacles, placed as its spec says, at least env.obstacle_clearance
// (plus the UAV radius) from every start and goal and not overlapping the others, raised onto
// the terrain under it. Fails with a clear error when the arena cannot hold them after many
// draws.
Expected<Geometry> PlaceObstacles(const config::EnvConfig& env, const ArenaSize& arena, const Terrain& terrain,
                                  double uav_radius, const std::vector<Eigen::Vector3d>& starts,
                                  const std::vector<Eigen::Vector3d>& goals, std::mt19937_64* rng);

}  // namespace cfsnav::actor::env
