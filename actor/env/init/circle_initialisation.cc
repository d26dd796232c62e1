#include <cmath>
#include <numbers>

#include "actor/env/init/initialisation.h"

namespace cfsnav::actor::env {

Expected<StartsAndGoals> CircleInitialisation::Draw(const config::EnvConfig& env, const ArenaSize&,
                                                    const Terrain& terrain, double uav_radius,
                                                    std::mt19937_64* rng) const {
  const int n = env.num_uavs();
  const double r = env.circle_radius();
  // Neighbours on the circle are 2 r sin(pi / n) apart: they must not start in contact.
  if (n > 1 && 2.0 * r * std::sin(std::numbers::pi / n) < 2.0 * uav_radius) {
    return InvalidArgument("env.circle_radius = " + std::to_string(r) + ": too small for " + std::to_string(n) +
                           " UAVs of radius " + std::to_string(uav_radius));
  }
  const double offset = std::uniform_real_distribution<double>(0.0, 2.0 * std::numbers::pi)(*rng);
  StartsAndGoals out;
  for (int i = 0; i < n; ++i) {
    const double a = offset + 2.0 * std::numbers::pi * i / n;
    const double x = r * std::cos(a), y = r * std::sin(a);
    out.starts.emplace_back(x, y, terrain.HeightAt(x, y) + env.circle_height());
    out.goals.emplace_back(-x, -y, terrain.HeightAt(-x, -y) + env.circle_height());
    out.yaws.push_back(a + std::numbers::pi);  // facing the centre, hence the goal
  }
  return out;
}

std::unique_ptr<Initialisation> MakeInitialisation(config::EnvConfig::Initialisation pattern) {
  if (pattern == config::EnvConfig::CIRCLE) return std::make_unique<CircleInitialisation>();
  return std::make_unique<RandomInitialisation>();
}

}  // namespace cfsnav::actor::env
