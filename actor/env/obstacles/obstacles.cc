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

double DrawFloatingCentre(double size, const Spot& at, const ArenaSize& arena, std::mt19937_64* rng) {
  const double lo = 0.5 * size, hi = std::max(lo, arena.z - 0.5 * size);
  if (at.altitude) return std::clamp(*at.altitude, lo, hi);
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
    case config::ObstacleSpec::UAV:
      return std::make_unique<UavObstacle>();
  }
  return std::make_unique<CubeObstacle>();
}

namespace {

// A spot for an obstacle of `spec`: uniform in the arena (kept half its largest size from the
// walls), or on a random UAV's start-goal line.
Spot DrawSpot(const config::ObstacleSpec& spec, const ArenaSize& arena, const Terrain& terrain,
              const std::vector<Eigen::Vector3d>& starts, const std::vector<Eigen::Vector3d>& goals,
              std::mt19937_64* rng) {
  const double margin = 0.5 * spec.max_size();
  const double x_lim = 0.5 * arena.x - margin, y_lim = 0.5 * arena.y - margin;
  if (spec.placement() != config::ObstacleSpec::ON_PATH || starts.empty()) {
    return {std::uniform_real_distribution<double>(-x_lim, x_lim)(*rng),
            std::uniform_real_distribution<double>(-y_lim, y_lim)(*rng), std::nullopt};
  }
  const std::size_t uav = std::uniform_int_distribution<std::size_t>(0, starts.size() - 1)(*rng);
  const double t = std::uniform_real_distribution<double>(0.25, 0.75)(*rng);
  const double offset = std::uniform_real_distribution<double>(-1.0, 1.0)(*rng);
  const Eigen::Vector3d on_line = starts[uav] + t * (goals[uav] - starts[uav]);
  Eigen::Vector2d across(-(goals[uav] - starts[uav]).y(), (goals[uav] - starts[uav]).x());
  across = across.norm() > 1e-9 ? across.normalized() : Eigen::Vector2d::UnitX();
  const double x = std::clamp(on_line.x() + offset * across.x(), -x_lim, x_lim);
  const double y = std::clamp(on_line.y() + offset * across.y(), -y_lim, y_lim);
  return {x, y, on_line.z() - terrain.HeightAt(on_line.x(), on_line.y())};
}

}  // namespace

Expected<Geometry> PlaceObstacles(const config::EnvConfig& env, const ArenaSize& arena, const Terrain& terrain,
                                  double uav_radius, const std::vector<Eigen::Vector3d>& starts,
                                  const std::vector<Eigen::Vector3d>& goals, std::mt19937_64* rng) {
  constexpr int kTries = 2000;
  std::vector<Eigen::Vector3d> keep_clear = starts;
  keep_clear.insert(keep_clear.end(), goals.begin(), goals.end());
  Geometry placed;
  for (int k = 0; k < env.obstacles_size(); ++k) {
    const auto& spec = env.obstacles(k);
    const auto shape = MakeObstacleShape(spec.shape());
    for (int n = 0; n < spec.count(); ++n) {
      bool ok = false;
      for (int attempt = 0; attempt < kTries && !ok; ++attempt) {
        Primitive p = shape->Make(spec, DrawSpot(spec, arena, terrain, starts, goals, rng), arena, rng);
        p.center.z() += terrain.LowestUnder(p.center.x(), p.center.y(), p.FootprintRadius());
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
