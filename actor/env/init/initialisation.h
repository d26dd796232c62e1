// Where the UAVs start and where their goals are: one Initialisation per pattern (random;
// circle and its jittered form; disc; a file each). Pure functions of their seed; thread-safe.
#pragma once

#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "actor/env/scenes/scene.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

struct StartsAndGoals {
  std::vector<Eigen::Vector3d> starts, goals;
  std::vector<double> yaws;  // initial heading of each UAV, radians
};

class Initialisation {
 public:
  virtual ~Initialisation() = default;
  // Heights are drawn above the local ground (`terrain`): the volume follows it.
  virtual Expected<StartsAndGoals> Draw(const config::EnvConfig& env, const ArenaSize& arena, const Terrain& terrain,
                                        double uav_radius, std::mt19937_64* rng) const = 0;
};

std::unique_ptr<Initialisation> MakeInitialisation(config::EnvConfig::Initialisation pattern);

// random: starts and goals uniform in the volume (kept uav_radius + 0.25 m from walls, floor and
// ceiling), starts at least min_separation apart, goals too, each goal at least
// min_start_goal_distance from its start; random headings. A head-on pair (a fraction
// head_on_pair_fraction of the pairs 2k, 2k+1) is drawn as one start and goal, the second UAV
// flying the first's path the other way; with head_on_pairs_level, at one height above the
// ground, the two facing each other.
class RandomInitialisation : public Initialisation {
 public:
  Expected<StartsAndGoals> Draw(const config::EnvConfig& env, const ArenaSize& arena, const Terrain& terrain,
                                double uav_radius, std::mt19937_64* rng) const override;
};

// circle: starts evenly on a circle of circle_radius at circle_height above the ground (at a seeded random
// rotation), each goal diametrically opposite; every UAV faces its goal. With `jitter`
// (circle_jitter), each start then moves by up to env.circle_jitter_position_m (uniform over
// that disc), circle_jitter_height_m (uniform, up or down), and its heading by up to
// circle_jitter_heading_deg; the goals stay the ring's opposite points.
class CircleInitialisation : public Initialisation {
 public:
  explicit CircleInitialisation(bool jitter);
  Expected<StartsAndGoals> Draw(const config::EnvConfig& env, const ArenaSize& arena, const Terrain& terrain,
                                double uav_radius, std::mt19937_64* rng) const override;

 private:
  bool jitter_;
};

// disc: starts uniform over the disc of circle_radius at circle_height above the ground,
// outside the centre's min_start_goal_distance / 2, at least min_separation apart and from
// every goal; each goal is its start's mirror through the centre; every UAV faces its goal.
class DiscInitialisation : public Initialisation {
 public:
  Expected<StartsAndGoals> Draw(const config::EnvConfig& env, const ArenaSize& arena, const Terrain& terrain,
                                double uav_radius, std::mt19937_64* rng) const override;
};

}  // namespace cfsnav::actor::env
