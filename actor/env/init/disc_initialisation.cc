#include <algorithm>
#include <cmath>
#include <numbers>

#include "actor/env/init/initialisation.h"

namespace cfsnav::actor::env {

Expected<StartsAndGoals> DiscInitialisation::Draw(const config::EnvConfig& env, const ArenaSize&,
                                                  const Terrain& terrain, double uav_radius,
                                                  std::mt19937_64* rng) const {
  const double r = env.circle_radius();
  // A start closer to the centre than half the start-goal distance would have its goal nearer
  // than that distance: those starts are not drawn.
  const double inner = 0.5 * env.min_start_goal_distance();
  if (inner >= r) {
    return InvalidArgument("env.min_start_goal_distance = " + std::to_string(env.min_start_goal_distance()) +
                           ": a disc of env.circle_radius = " + std::to_string(r) +
                           " has no start that far from its mirrored goal");
  }
  const double separation = std::max<double>(env.min_separation(), 2.0 * uav_radius + 0.05);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr int kTries = 10000;
  StartsAndGoals out;
  for (int i = 0; i < env.num_uavs(); ++i) {
    bool ok = false;
    for (int attempt = 0; attempt < kTries && !ok; ++attempt) {
      // Uniform over the disc's area between the inner radius and r; the radius, then the bearing.
      const double rho = std::sqrt(inner * inner + (r * r - inner * inner) * unit(*rng));
      const double bearing = 2.0 * std::numbers::pi * unit(*rng);
      const double x = rho * std::cos(bearing), y = rho * std::sin(bearing);
      const Eigen::Vector3d s(x, y, terrain.HeightAt(x, y) + env.circle_height());
      const Eigen::Vector3d g(-x, -y, terrain.HeightAt(-x, -y) + env.circle_height());
      // The mirror keeps distances: starts apart means goals apart. A start must also keep
      // clear of every goal, since some UAVs arrive before others leave.
      ok = std::all_of(out.starts.begin(), out.starts.end(),
                       [&](const Eigen::Vector3d& q) { return (s - q).norm() >= separation; }) &&
           std::all_of(out.goals.begin(), out.goals.end(),
                       [&](const Eigen::Vector3d& q) { return (s - q).norm() >= separation; }) &&
           (s - g).norm() >= separation;
      if (ok) {
        out.starts.push_back(s);
        out.goals.push_back(g);
        out.yaws.push_back(bearing + std::numbers::pi);  // facing the centre, hence the goal
      }
    }
    if (!ok) {
      return InvalidArgument("env.num_uavs = " + std::to_string(env.num_uavs()) +
                             ": cannot place that many starts in a disc of env.circle_radius = " + std::to_string(r) +
                             " with env.min_separation = " + std::to_string(env.min_separation()));
    }
  }
  return out;
}

}  // namespace cfsnav::actor::env
