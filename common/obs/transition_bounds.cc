#include "common/obs/transition_bounds.h"

#include <algorithm>
#include <cmath>

namespace cfsnav::obs {

TransitionBounds TransitionBounds::FromConfig(const config::Config& c) {
  const config::UavConfig& u = c.uav();
  const config::RealismConfig& noise = c.realism();
  const bool lateral = u.action_mode() == config::UavConfig::LATERAL;
  // The velocity follows the command at first order and never overshoots it.
  const double forward = std::max(std::abs(u.min_forward_speed()), std::abs(u.max_forward_speed()));
  const double third = lateral ? u.max_lateral_speed() : u.max_yaw_rate();
  TransitionBounds b;
  b.max_abs_velocity = {forward + kNoiseSigmas * noise.velocity_noise_mps(),
                        u.max_climb_speed() + kNoiseSigmas * noise.velocity_noise_mps(),
                        third + kNoiseSigmas * (lateral ? noise.velocity_noise_mps() : noise.yaw_rate_noise_radps())};
  // The farthest a UAV moves in one action: its fastest speed for the action period.
  const double speed = std::hypot(forward, u.max_climb_speed(), lateral ? u.max_lateral_speed() : 0.0);
  const double step_m = speed * c.env().action_period_s();
  // A UAV flies inside the volume, whose floor and ceiling ride on the ground's relief, and at
  // most one step past it when it leaves; its goal is inside.
  const config::EnvConfig& e = c.env();
  const double height = e.arena_z() + 2.0 * e.scenery().relief_m();
  const double goal_noise = kNoiseSigmas * std::hypot(noise.goal_noise_horizontal_m(), noise.goal_noise_horizontal_m(),
                                                      noise.goal_noise_vertical_m());
  b.max_goal_distance = std::hypot(e.arena_x(), e.arena_y(), height) + step_m + goal_noise;
  // actor/env/reward.h: r = r_goal + r_avoid, r_goal the arrival reward or progress_weight x
  // progress (at most one step), r_avoid the collision reward or at most avoid_weight x d_safe.
  const config::RewardConfig& r = c.reward();
  b.max_abs_reward = std::max<double>(std::abs(r.arrival_reward()), r.progress_weight() * step_m) +
                     std::max<double>(std::abs(r.collision_reward()), r.avoid_weight() * r.safe_distance());
  return b;
}

}  // namespace cfsnav::obs
