#include "common/util/stop_signal.h"

#include <csignal>

namespace cfsnav {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is set from a signal handler");

void OnSignal(int) { g_stop = true; }

}  // namespace

const std::atomic<bool>& InstallStopSignal() {
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  return g_stop;
}

}  // namespace cfsnav
