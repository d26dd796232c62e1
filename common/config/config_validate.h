// Validate(): every range declared in the schema (options.proto: min, max, gt, lt), finiteness
// of every float, and the cross-field rules. The first violation is returned as one line naming
// the field and its value, e.g. `env.num_uavs = 0: must be in [1, 64]`.
// Pure function; thread-safe.
#pragma once

#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav {

Status Validate(const config::Config& config);

// Spatial size of the encoder's last conv output for an input of `size` pixels: the first conv
// has stride 2, the others stride 1, all 3x3 without padding. Below 1 means "too small".
int EncoderOutputSize(int size, int num_conv_layers);

}  // namespace cfsnav
