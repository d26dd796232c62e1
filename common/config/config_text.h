// The effective configuration as text: every field written out, defaults included, so that a
// run directory records exactly what ran and `cfsnav-config print` output loads back to the same
// config; and the copy of a config that may be written down, its secrets redacted. Pure
// functions; thread-safe.
#pragma once

#include <string>

#include "config.pb.h"

namespace cfsnav {

// A copy of `config` with every unset scalar field set explicitly to its default and every
// sub-message present. Equal configs (field for field, defaults included) give equal results.
config::Config WithExplicitDefaults(const config::Config& config);

// Text format of WithExplicitDefaults(config).
std::string EffectiveConfigText(const config::Config& config);

// What a secret's field holds in a copy of a config that is written down (a run directory's
// config.pbtxt, a checkpoint's config_text): never the secret. The dashboard refuses it as a token.
inline constexpr const char* kRedactedSecret = "<redacted>";
// `config` with dashboard.access_token, when set, replaced by kRedactedSecret (a token file's
// path is kept: it names the secret, it is not one).
config::Config WithSecretsRedacted(const config::Config& config);

}  // namespace cfsnav
