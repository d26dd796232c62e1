// One training batch as replay samples it and the SAC update consumes it. Its own header so
// that replay, ingest and their tests (the TSan tree) need nothing of the networks.
#pragma once

#include "common/nn/tensor.h"

namespace cfsnav::learner::sac {

// Frames NCHW in [0, 1] (k stacked frames), actions in [-1, 1]; one row per transition.
struct Batch {
  nn::Mat frames, vec, action, reward, not_done, next_frames, next_vec;
  int size() const { return static_cast<int>(frames.rows()); }
};

}  // namespace cfsnav::learner::sac
