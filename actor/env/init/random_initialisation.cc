#include <algorithm>
#include <cmath>
#include <numbers>

#include "actor/env/init/initialisation.h"

namespace cfsnav::actor::env {
namespace {

bool FarFromAll(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& others, double min_distance) {
  return std::all_of(others.begin(), others.end(),
                     [&](const Eigen::Vector3d& q) { return (p - q).norm() >= min_distance; });
}

}  // namespace

Expected<StartsAndGoals> RandomInitialisation::Draw(const config::EnvConfig& env, const ArenaSize& arena,
                                                    const Terrain& terrain, double uav_radius,
                                                    std::mt19937_64* rng) const {
  const double margin = uav_radius + 0.25;
  std::uniform_real_distribution<double> ux(-0.5 * arena.x + margin, 0.5 * arena.x - margin);
  std::uniform_real_distribution<double> uy(-0.5 * arena.y + margin, 0.5 * arena.y - margin);
  std::uniform_real_distribution<double> uz(margin, std::max(margin, arena.z - margin));
  std::uniform_real_distribution<double> yaw(-std::numbers::pi, std::numbers::pi);
  const double separation = std::max<double>(env.min_separation(), 2.0 * uav_radius + 0.05);
  constexpr int kTries = 10000;
  // Drawn only when asked for, so runs without head-on pairs keep their draws.
  std::bernoulli_distribution head_on(env.head_on_pair_fraction());
  StartsAndGoals out;
  for (int i = 0; i < env.num_uavs();) {
    const bool pair = i % 2 == 0 && i + 1 < env.num_uavs() && env.head_on_pair_fraction() > 0 && head_on(*rng);
    bool ok = false;
    for (int attempt = 0; attempt < kTries && !ok; ++attempt) {
      // One draw after another, in a fixed order (z, y, x; start, then goal): arguments of one
      // call are evaluated in an unspecified order, which gcc and clang resolve differently.
      Eigen::Vector3d s, g;
      for (Eigen::Vector3d* p : {&s, &g}) {
        p->z() = uz(*rng);
        p->y() = uy(*rng);
        p->x() = ux(*rng);
      }
      if (pair && env.head_on_pairs_level()) g.z() = s.z();
      s.z() += terrain.HeightAt(s.x(), s.y());
      g.z() += terrain.HeightAt(g.x(), g.y());
      ok = (s - g).norm() >= std::max<double>(env.min_start_goal_distance(), pair ? separation : 0) &&
           FarFromAll(s, out.starts, separation) && FarFromAll(g, out.goals, separation);
      // The pair's second UAV starts at g and flies to s.
      if (pair) ok = ok && FarFromAll(g, out.starts, separation) && FarFromAll(s, out.goals, separation);
      if (ok) {
        // A level pair faces each other; its headings are drawn all the same, so the draws
        // that follow do not depend on it.
        const bool facing = pair && env.head_on_pairs_level();
        const double drawn = yaw(*rng);
        out.starts.push_back(s);
        out.goals.push_back(g);
        out.yaws.push_back(facing ? std::atan2(g.y() - s.y(), g.x() - s.x()) : drawn);
        if (pair) {
          const double drawn_second = yaw(*rng);
          out.starts.push_back(g);
          out.goals.push_back(s);
          out.yaws.push_back(facing ? std::atan2(s.y() - g.y(), s.x() - g.x()) : drawn_second);
        }
      }
    }
    if (!ok) {
      return InvalidArgument("env.num_uavs = " + std::to_string(env.num_uavs()) +
                             ": cannot place that many starts and goals with env.min_separation = " +
                             std::to_string(env.min_separation()) + " in the arena");
    }
    i += pair ? 2 : 1;
  }
  return out;
}

}  // namespace cfsnav::actor::env
