// The config the fuzz targets build their networks from: the smallest shape that still has
// every layer (4 conv, CFS on both positions), so that an execution costs microseconds.
// Header-only; for tests/fuzz only.
#pragma once

#include <cstdlib>

#include "common/config/config_loader.h"
#include "common/config/config_validate.h"

namespace cfsnav::fuzz {

inline config::Config SmallConfig() {
  auto config = ParseConfigText(
      "camera { width: 16 height: 16 frame_stack: 2 }\n"
      "network { num_filters: 2 latent_dim: 4 hidden_dim: 8 cfs { mlp_hidden: 2 } }\n",
      "<fuzz small config>");
  if (!config.ok() || !Validate(*config).ok()) std::abort();
  return *config;
}

}  // namespace cfsnav::fuzz
