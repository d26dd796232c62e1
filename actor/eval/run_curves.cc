#include "actor/eval/run_curves.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>

#include "common/metrics/metrics_log.h"
#include "common/metrics/run_layout.h"
#include "common/metrics/training_keys.h"
#include "common/metrics/validation_log.h"

namespace cfsnav::actor::eval {
namespace {

template <typename Lines, typename Value>
std::vector<std::pair<double, double>> Curve(const Lines& lines, const Value& value) {
  std::map<double, double> points;
  for (const auto& line : lines) {
    const auto p = value(line);
    if (p) points[p->first] = p->second;
  }
  return {points.begin(), points.end()};
}

}  // namespace

RunCurves ReadRunCurves(const std::string& run_dir) {
  RunCurves c;
  c.validation =
      Curve(metrics::ReadValidationLog(metrics::ValidationLogPath(run_dir)), [](const metrics::ValidationResult& r) {
        return std::optional<std::pair<double, double>>({static_cast<double>(r.update), 100 * r.success_rate});
      });
  const Expected<std::vector<metrics::MetricsRecord>> log = metrics::ReadMetricsLog(metrics::MetricsLogPath(run_dir));
  const std::vector<metrics::MetricsRecord> lines = log.ok() ? *log : std::vector<metrics::MetricsRecord>();
  c.training = Curve(lines, [](const metrics::MetricsRecord& r) -> std::optional<std::pair<double, double>> {
    const auto update = r.Get(metrics::training::kUpdate), success = r.Get(metrics::training::kSuccessRate);
    if (!update || !success || static_cast<int64_t>(*update) % 100 != 0) return std::nullopt;
    return std::pair<double, double>{*update, 100 * *success};
  });
  c.wall_time = Curve(lines, [](const metrics::MetricsRecord& r) -> std::optional<std::pair<double, double>> {
    const auto update = r.Get(metrics::training::kUpdate), wall = r.Get(metrics::training::kWallTime);
    if (!update || !wall) return std::nullopt;
    return std::pair<double, double>{*update, *wall};
  });
  return c;
}

RunQuality QualityOf(const RunCurves& c, double target) {
  std::vector<std::pair<int64_t, double>> validations;
  for (const auto& [update, success] : c.validation)
    validations.emplace_back(static_cast<int64_t>(update), success / 100);
  return Quality(validations, target, [&c](int64_t update) {
    const auto at = std::lower_bound(c.wall_time.begin(), c.wall_time.end(),
                                     std::pair<double, double>{static_cast<double>(update), -1e300});
    return at == c.wall_time.end() ? std::numeric_limits<double>::quiet_NaN() : at->second;
  });
}

}  // namespace cfsnav::actor::eval
