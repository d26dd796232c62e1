// The largest values a step of the environment can hold under a config: the bounds the learner
// checks every transition against (dds::CheckTransitions refuses a step outside them as
// kOutOfBounds), so that a publisher cannot fill replay with a reward of 1e30 or a goal a
// kilometre away that are finite but no UAV could report. The owner of those bounds; they
// follow the formulas of actor/env (reward.h, uav_dynamics.h, realism.h) with slack, and
// tests/unit/actor/env/transition_bounds_test.cc holds them against those formulas' extremes and
// against real episodes. A value type; pure and thread-safe.
#pragma once

#include <array>

#include "config.pb.h"

namespace cfsnav::obs {

// Gaussian input noise (realism.*_noise) is bounded at this many standard deviations: more than
// std::normal_distribution ever draws (its polar method from 53-bit uniforms reaches at most
// sqrt(-2 ln 2^-104), about 12), so honest noise never meets a bound.
inline constexpr double kNoiseSigmas = 16;

struct TransitionBounds {
  double max_abs_reward = 0;     // |r| of any step
  double max_goal_distance = 0;  // the norm of the goal in the body frame (vector obs 0-2)
  // |forward speed|, |climb speed|, |yaw rate or lateral speed| (vector obs 3-5), in the
  // command's units.
  std::array<double, 3> max_abs_velocity{};

  static TransitionBounds FromConfig(const config::Config& config);
};

}  // namespace cfsnav::obs
