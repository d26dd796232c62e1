#include "common/metrics/run_layout.h"

#include <filesystem>

namespace cfsnav::metrics {
namespace {

std::string InRunDir(const std::string& run_dir, const char* name) {
  return (std::filesystem::path(run_dir) / name).string();
}

}  // namespace

std::string MetricsLogPath(const std::string& run_dir) { return InRunDir(run_dir, "metrics.jsonl"); }
std::string ValidationLogPath(const std::string& run_dir) { return InRunDir(run_dir, "eval.jsonl"); }
std::string MaskLogPath(const std::string& run_dir) { return InRunDir(run_dir, "cfs_masks.jsonl"); }
std::string RunConfigPath(const std::string& run_dir) { return InRunDir(run_dir, "config.pbtxt"); }

}  // namespace cfsnav::metrics
