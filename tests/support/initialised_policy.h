// Policies for the flight tests without a training run: a config's networks with initialised
// weights, as a checkpoint would hold them, and random observations in the units the policy
// library takes (depth in metres, some outside the camera's range to exercise its clipping).
// Test-only; thread-compatible.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "common/checkpoint/checkpoint_policy.h"
#include "common/config/config_loader.h"
#include "common/nn/parameter.h"
#include "common/obs/camera_model.h"
#include "common/policy/policy.h"
#include "common/policy/policy_spec.h"

namespace cfsnav::testing {

// configs/<relative>, as loaded by every binary.
inline config::Config RepoConfig(const std::string& relative) {
  auto c = LoadConfigFile(std::string(CFSNAV_SOURCE_DIR) + "/configs/" + relative);
  if (!c.ok()) throw std::runtime_error(c.status().message());
  return *c;
}

inline checkpoint::CheckpointPolicy InitialisedPolicy(const config::Config& config, uint64_t seed,
                                                      int64_t updates = 1234) {
  policy::Policy p(policy::PolicySpecFromConfig(config));
  p.Init(seed);
  checkpoint::CheckpointPolicy c;
  c.source = "initialised-" + std::to_string(seed);
  c.config = config;
  nn::FlattenValues(p.Parameters(), &c.policy);
  c.fingerprint = p.fingerprint();
  c.updates = updates;
  c.crc32 = 0x1234abcdu;
  return c;
}

struct Observations {
  int uavs = 0;
  std::vector<float> depth, goal, velocity;
};

inline Observations RandomObservations(const config::Config& config, int uavs, uint64_t seed) {
  const obs::CameraModel camera = obs::CameraModel::FromConfig(config.camera());
  const int frames = config.camera().frame_stack();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> depth(static_cast<float>(camera.min_range) - 0.5f,
                                              static_cast<float>(camera.max_range) + 2.0f);
  std::uniform_real_distribution<float> goal(-10.0f, 10.0f), velocity(-1.0f, 1.0f);
  Observations o;
  o.uavs = uavs;
  o.depth.resize(static_cast<std::size_t>(uavs) * frames * camera.width * camera.height);
  for (float& d : o.depth) d = depth(rng);
  for (int i = 0; i < 3 * uavs; ++i) {
    o.goal.push_back(goal(rng));
    o.velocity.push_back(velocity(rng));
  }
  return o;
}

}  // namespace cfsnav::testing
