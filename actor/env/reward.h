// The paper's reward, per UAV and step (r = r_goal + r_avoid):
//   r_goal  = arrival_reward                        if ||p_t - g|| < goal_radius
//           = progress_weight * (||p_{t-1} - g|| - ||p_t - g||)   otherwise
//   r_avoid = collision_reward                      if the UAV failed this step (a collision,
//                                                    ground contact or leaving the volume)
//           = -avoid_weight * max(safe_distance - d_min, 0)       otherwise
// with d_min the nearest depth in the UAV's own image of what it can hit (hazard_depth.h).
// Pure; thread-safe.
#pragma once

#include "config.pb.h"

namespace cfsnav::actor::env {

struct RewardInputs {
  double previous_distance = 0;  // to the goal at the start of the step, metres
  double distance = 0;           // at its end
  bool failed = false;
  double min_depth = 0;  // d_min, metres
};

struct RewardTerms {
  double goal = 0, avoid = 0;
  bool arrived = false;
  double total() const { return goal + avoid; }
};

RewardTerms ComputeReward(const config::RewardConfig& reward, double goal_radius, const RewardInputs& in);

}  // namespace cfsnav::actor::env
