#include "common/metrics/validation_log.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/metrics/metrics_log.h"

namespace cfsnav::metrics {
namespace {

constexpr double kMaxCount = 4.0e18;  // below 2^63

}  // namespace

MetricsRecord ValidationResult::ToRecord() const {
  MetricsRecord r;
  r.Set("update", static_cast<double>(update));
  r.Set("success_rate", success_rate);
  r.Set("spl", spl);
  r.Set("extra_distance", extra_distance);
  r.Set("speed", speed);
  r.Set("uav_episodes", static_cast<double>(uav_episodes));
  r.Set("seconds", seconds);
  r.Set("best_update", static_cast<double>(best_update));
  r.Set("best_success_rate", best_success_rate);
  return r;
}

Expected<ValidationResult> ValidationResult::FromRecord(const MetricsRecord& record) {
  ValidationResult v;
  for (const auto& [name, field] :
       std::initializer_list<std::pair<const char*, double*>>{{"success_rate", &v.success_rate},
                                                              {"spl", &v.spl},
                                                              {"extra_distance", &v.extra_distance},
                                                              {"speed", &v.speed},
                                                              {"seconds", &v.seconds},
                                                              {"best_success_rate", &v.best_success_rate}}) {
    const auto value = record.Get(name);
    if (!value) return InvalidArgument(std::string("validation line without \"") + name + "\"");
    *field = *value;
  }
  for (const auto& [name, field] : std::initializer_list<std::pair<const char*, int64_t*>>{
           {"update", &v.update}, {"uav_episodes", &v.uav_episodes}, {"best_update", &v.best_update}}) {
    const auto value = record.Get(name);
    if (!value) return InvalidArgument(std::string("validation line without \"") + name + "\"");
    // A count: whole, not negative, and inside int64 (inf or 1e300 must not reach the cast).
    if (!(*value >= 0 && *value <= kMaxCount) || std::floor(*value) != *value) {
      return InvalidArgument(std::string("validation line: \"") + name + "\" = " + std::to_string(*value) +
                             " is not a count");
    }
    *field = static_cast<int64_t>(*value);
  }
  return v;
}

Expected<ValidationResult> ParseValidationLine(std::string_view line) {
  CFSNAV_ASSIGN_OR_RETURN(const MetricsRecord record, MetricsRecord::Parse(line));
  return ValidationResult::FromRecord(record);
}

std::vector<ValidationResult> ReadValidationLog(const std::string& path) {
  std::vector<ValidationResult> results;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (auto v = ParseValidationLine(line); v.ok()) results.push_back(*v);
  }
  return results;
}

Status AppendValidation(const std::string& path, const ValidationResult& result) {
  CFSNAV_ASSIGN_OR_RETURN(MetricsLog log, MetricsLog::Open(path));
  return log.Append(result.ToRecord());
}

std::optional<ValidationResult> ValidationLogWatch::Latest() {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path_, ec);
  if (ec || size == size_) return latest_;
  size_ = size;
  const std::vector<ValidationResult> all = ReadValidationLog(path_);
  if (!all.empty()) latest_ = all.back();
  return latest_;
}

bool BetterValidation(const ValidationResult& candidate, const ValidationResult& best) {
  if (candidate.success_rate != best.success_rate) return candidate.success_rate > best.success_rate;
  return candidate.spl > best.spl;
}

}  // namespace cfsnav::metrics
