// Whether a trained policy reacts to another UAV ahead (issue 31: can UAVs see each other?).
// For each distance d, two UAVs in the playground start level and head-on d apart (the circle
// of radius d / 2, lockstep): UAV 0's first observation with UAV 1 in it, and the same episode
// with UAV 1 taken out (the one-UAV circle of the same seed puts UAV 0 at the same pose,
// facing the same goal). The policy's mean actions on the two observations differ by the
// reaction to UAV 1 alone. Pure; thread-safe with a thread-safe camera factory.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "actor/env/swarm_env.h"
#include "common/checkpoint/checkpoint_policy.h"
#include "common/util/status.h"

namespace cfsnav::actor::eval {

struct Reaction {
  double distance = 0;                   // metres between the two UAVs
  std::array<float, 3> with{}, alone{};  // UAV 0's mean action, with UAV 1 ahead and without
  float change() const;                  // the largest |with - alone| over the three actions
};

// `config`: the checkpoint's network (its config, with any overrides); `approach` (may be null)
// receives UAV 0's normalised depth image with UAV 1 ahead, one per distance.
Expected<std::vector<Reaction>> MeasureReaction(const config::Config& config,
                                                const checkpoint::CheckpointPolicy& policy,
                                                std::span<const double> distances, const env::CameraFactory& cameras,
                                                std::vector<float>* approach);

}  // namespace cfsnav::actor::eval
