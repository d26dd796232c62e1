// DDS Security for a participant: the Cyclone DDS participant QoS properties (dds.sec.*) that
// load the authentication, access-control and cryptography plugins with one identity's files,
// from transport.security (config.proto, SecurityConfig). Every file is checked to exist
// first, so that a missing one is an error naming the field and the path, not a participant
// that fails to authenticate without saying why. Pure; thread-safe.
#pragma once

#include <string>

#include "common/dds/dds.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::dds {

// Empty when security is off. `role_identity` is the identity when security.identity is empty
// ("learner", "actor-3").
Expected<Properties> SecurityProperties(const config::SecurityConfig& security, const std::string& role_identity);

// Where the build found Cyclone's security plugins (security.plugin_dir's default).
const char* DefaultSecurityPluginDir();

}  // namespace cfsnav::dds
