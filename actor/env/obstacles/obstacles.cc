#include "actor/env/obstacles/obstacles.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "actor/env/obstacles/shapes.h"

namespace cfsnav::actor::env {

double DrawSize(const config::ObstacleSpec& spec, std::mt19937_64* rng) {
  return std::uniform_real_distribution<double>(spec.min_size(), spec.max_size())(*rng);
}

double DrawHeight(const config::ObstacleSpec& spec, const ArenaSize& arena, std::mt19937_64* rng) {
  const double h = std::uniform_real_distribution<double>(spec.min_height(), spec.max_height())(*rng);
  return std::min(h, arena.z);
}

double DrawFloatingCentre(double size, const ArenaSize& arena, std::mt19937_64* rng) {
  const double lo = 0.5 * size, hi = std::max(lo, arena.z - 0.5 * size);
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

double DrawYaw(std::mt19937_64* rng) {
  return std::uniform_real_distribution<double>(-std::numbers::pi, std::numbers::pi)(*rng);
}

std::unique_ptr<ObstacleShape> MakeObstacleShape(config::ObstacleSpec::Shape shape) {
  switch (shape) {
    case config::ObstacleSpec::CUBE:
      return std::make_unique<CubeObstacle>();
    case config::ObstacleSpec::SPHERE:
      return std::make_unique<SphereObstacle>();
    case config::ObstacleSpec::TRIANGLE:
      return std::make_unique<TriangleObstacle>();
    case config::ObstacleSpec::CYLINDER:
      return std::make_unique<CylinderObstacle>();
  }
  return std::make_unique<CubeObstacle>();
}

Expected<Geometry> PlaceObstacles(const config::EnvConfig& env, const ArenaSize& arena, double uav_radius,
                                  const std::vector<Eigen::Vector3d>& keep_clear, std::mt19937_64* rng) {
  constexpr int kTries = 2000;
  Geometry placed;
  for (int k = 0; k < env.obstacles_size(); ++k) {
    const auto& spec = env.obstacles(k);
    const auto shape = MakeObstacleShape(spec.shape());
    for (int n = 0; n < spec.count(); ++n) {
      bool ok = false;
      for (int attempt = 0; attempt < kTries && !ok; ++attempt) {
        const double margin = 0.5 * spec.max_size();
        std::uniform_real_distribution<double> ux(-0.5 * arena.x + margin, 0.5 * arena.x - margin);
        std::uniform_real_distribution<double> uy(-0.5 * arena.y + margin, 0.5 * arena.y - margin);
        const Primitive p = shape->Make(spec, ux(*rng), uy(*rng), arena, rng);
        ok = std::all_of(keep_clear.begin(), keep_clear.end(), [&](const Eigen::Vector3d& q) {
          return p.ClearanceTo(q) >= env.obstacle_clearance() + uav_radius;
        });
        ok = ok && std::all_of(placed.begin(), placed.end(), [&](const Primitive& o) {
               return std::hypot(o.center.x() - p.center.x(), o.center.y() - p.center.y()) >
                      o.FootprintRadius() + p.FootprintRadius();
             });
        if (ok) placed.push_back(p);
      }
      if (!ok) {
        return InvalidArgument("env.obstacles[" + std::to_string(k) + "]: cannot place obstacle " +
                               std::to_string(n + 1) + " of " + std::to_string(spec.count()) +
                               " clear of the starts, goals and other obstacles (" + std::to_string(kTries) +
                               " draws); fewer or smaller obstacles, or a smaller obstacle_clearance");
      }
    }
  }
  return placed;
}

}  // namespace cfsnav::actor::env
