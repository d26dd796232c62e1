// `--set path.to.field=value` overrides, applied after the file is loaded and before Validate().
// Paths name fields as in the text format; repeated message fields take an index
// (`env.obstacles[0].count=4`; the index one past the end appends an element). A message-typed
// field takes a text-format value (`env.obstacles[0]={shape: CYLINDER count: 4}`), or @FILE, a
// file holding it (`realism=@configs/realism/airsim_ros.pbtxt`), which replaces the field whole. Values are
// type-checked by the protobuf text parser; errors name the assignment and the problem.
// Pure functions; thread-safe on distinct configs.
#pragma once

#include <string>
#include <vector>

#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav {

Status ApplyOverride(const std::string& assignment, config::Config* config);

// Applies them in order; stops at the first error.
Status ApplyOverrides(const std::vector<std::string>& assignments, config::Config* config);

}  // namespace cfsnav
