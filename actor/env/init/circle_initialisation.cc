#include <cmath>
#include <numbers>

#include "actor/env/init/initialisation.h"

namespace cfsnav::actor::env {

CircleInitialisation::CircleInitialisation(bool jitter) : jitter_(jitter) {}

Expected<StartsAndGoals> CircleInitialisation::Draw(const config::EnvConfig& env, const ArenaSize&,
                                                    const Terrain& terrain, double uav_radius,
                                                    std::mt19937_64* rng) const {
  const int n = env.num_uavs();
  const double r = env.circle_radius();
  // Neighbours on the circle are 2 r sin(pi / n) apart: they must not start in contact, the
  // jitter included (each may move toward the other by circle_jitter_position_m).
  const double jitter = jitter_ ? env.circle_jitter_position_m() : 0.0;
  if (n > 1 && 2.0 * r * std::sin(std::numbers::pi / n) - 2.0 * jitter < 2.0 * uav_radius) {
    return InvalidArgument("env.circle_radius = " + std::to_string(r) + ": too small for " + std::to_string(n) +
                           " UAVs of radius " + std::to_string(uav_radius) +
                           (jitter_ ? " with env.circle_jitter_position_m = " + std::to_string(jitter) : ""));
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0), symmetric(-1.0, 1.0);
  const double offset = 2.0 * std::numbers::pi * unit(*rng);
  StartsAndGoals out;
  for (int i = 0; i < n; ++i) {
    const double a = offset + 2.0 * std::numbers::pi * i / n;
    const double x = r * std::cos(a), y = r * std::sin(a);
    // The goal is the ring's opposite point; only the start moves, so that the paths no longer
    // all meet at the centre.
    out.goals.emplace_back(-x, -y, terrain.HeightAt(-x, -y) + env.circle_height());
    Eigen::Vector3d s(x, y, env.circle_height());
    double yaw = a + std::numbers::pi;  // facing the centre, hence the goal
    if (jitter_) {
      // One draw after another in a fixed order: the offset's radius (uniform over its disc)
      // and bearing, the height, the heading.
      const double rho = jitter * std::sqrt(unit(*rng)), bearing = 2.0 * std::numbers::pi * unit(*rng);
      s.x() += rho * std::cos(bearing);
      s.y() += rho * std::sin(bearing);
      s.z() += env.circle_jitter_height_m() * symmetric(*rng);
      yaw += env.circle_jitter_heading_deg() * std::numbers::pi / 180.0 * symmetric(*rng);
    }
    s.z() += terrain.HeightAt(s.x(), s.y());
    out.starts.push_back(s);
    out.yaws.push_back(yaw);
  }
  return out;
}

std::unique_ptr<Initialisation> MakeInitialisation(config::EnvConfig::Initialisation pattern) {
  switch (pattern) {
    case config::EnvConfig::CIRCLE:
      return std::make_unique<CircleInitialisation>(false);
    case config::EnvConfig::CIRCLE_JITTER:
      return std::make_unique<CircleInitialisation>(true);
    case config::EnvConfig::DISC:
      return std::make_unique<DiscInitialisation>();
    case config::EnvConfig::RANDOM:
      break;
  }
  return std::make_unique<RandomInitialisation>();
}

}  // namespace cfsnav::actor::env
