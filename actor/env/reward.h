// The paper's reward, per UAV and step (r = r_goal + r_avoid):
//   r_goal  = arrival_reward                        if ||p_t - g|| < goal_radius
//           = progress_weight * (||p_{t-1} - g|| - ||p_t - g||)   otherwise
//   r_avoid = collision_reward                      if the UAV collided this step
//           = -avoid_weight * max(safe_distance - d_min, 0)       otherwise
// with d_min the smallest metric depth in the UAV's own image. Pure; thread-safe.
#pragma once

#include "config.pb.h"

namespace cfsnav::actor::env {

struct RewardInputs {
  double previous_distance = 0;  // to the goal at the start of the step, metres
  double distance = 0;           // at its end
  bool collided = false;
  double min_depth = 0;  // metres
};

struct RewardTerms {
  double goal = 0, avoid = 0;
  bool arrived = false;
  double total() const { return goal + avoid; }
};

RewardTerms ComputeReward(const config::RewardConfig& reward, double goal_radius, const RewardInputs& in);

}  // namespace cfsnav::actor::env
