// The process-wide "please stop" flag of cfsnav's long-running binaries: SIGTERM and SIGINT
// set it, loops poll it and wind down (flush, checkpoint, exit 0). Call InstallStopSignal()
// once from main(); the flag is lock-free and safe to read from any thread.
#pragma once

#include <atomic>

namespace cfsnav {

// Installs the SIGTERM/SIGINT handlers (idempotent) and returns the flag they set.
const std::atomic<bool>& InstallStopSignal();

}  // namespace cfsnav
