#include "actor/env/reward.h"

#include <algorithm>

namespace cfsnav::actor::env {

RewardTerms ComputeReward(const config::RewardConfig& r, double goal_radius, const RewardInputs& in) {
  RewardTerms t;
  t.arrived = in.distance < goal_radius;
  t.goal = t.arrived ? r.arrival_reward() : r.progress_weight() * (in.previous_distance - in.distance);
  t.avoid = in.failed ? r.collision_reward() : -r.avoid_weight() * std::max(r.safe_distance() - in.min_depth, 0.0);
  return t;
}

}  // namespace cfsnav::actor::env
