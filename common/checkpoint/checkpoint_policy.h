// What evaluation and export take from a learner checkpoint: the policy as broadcast (its flat
// parameters and architecture fingerprint), the effective training config it was written
// with, its update count, and the file's CRC (the Checkpoint message's crc32, which names the
// source of an exported policy). A path is a checkpoint file, or a run directory (its newest
// valid checkpoint, skipping corrupt ones with a warning). Pure; thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::checkpoint {

struct CheckpointPolicy {
  std::string source;  // the file read
  config::Config config;
  std::vector<float> policy;
  uint64_t fingerprint = 0;
  int64_t updates = 0;
  uint32_t crc32 = 0;
};

// kNotFound for a missing path or an empty run directory; kInvalidArgument (naming the file)
// for a corrupt checkpoint, one without a policy or without a loadable config.
Expected<CheckpointPolicy> LoadCheckpointPolicy(const std::string& path);

}  // namespace cfsnav::checkpoint
