// The effective configuration as text: every field written out, defaults included, so that a
// run directory records exactly what ran and `cfsnav-config print` output loads back to the same
// config. Pure functions; thread-safe.
#pragma once

#include <string>

#include "config.pb.h"

namespace cfsnav {

// A copy of `config` with every unset scalar field set explicitly to its default and every
// sub-message present. Equal configs (field for field, defaults included) give equal results.
config::Config WithExplicitDefaults(const config::Config& config);

// Text format of WithExplicitDefaults(config).
std::string EffectiveConfigText(const config::Config& config);

}  // namespace cfsnav
