// The shapes and constants of the networks, derived once from the config; everything that
// builds a network (actor processes, the learner, tests, benchmarks) starts from a PolicySpec.
// A value type.
#pragma once

#include "config.pb.h"

namespace cfsnav::policy {

inline constexpr int kVectorObsDim = 6;  // goal in the body frame (3) + own velocity (3)
inline constexpr int kActionDim = 3;     // forward speed, climb speed, yaw rate

struct CfsSpec {
  bool enabled = true;
  float eps = 1e-8f;
  int mlp_hidden = 64;
  float init_weight = 1.0f;
  bool on_visual_latent = true;
  bool on_actor_input = false;
  bool on_hidden1 = true;
  bool on_hidden2 = false;
};

struct PolicySpec {
  int frames = 4;
  int height = 84;
  int width = 84;
  int num_conv_layers = 4;
  int num_filters = 32;
  int latent_dim = 50;
  int hidden_dim = 1024;
  float log_std_min = -10.0f;
  float log_std_max = 2.0f;
  CfsSpec cfs;
};

PolicySpec PolicySpecFromConfig(const config::Config& config);

}  // namespace cfsnav::policy
