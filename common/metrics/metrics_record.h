// One line of a learner's metrics log, <run_dir>/metrics.jsonl: the owner of that format. The
// learner writes a MetricsRecord per metrics_every_updates; the dashboard's history, the
// launcher's progress line, cfsnav-plot and the tests read it back through Parse, never by
// matching text.
//
//   {"update":10,"wall_time":3.2,...,"critic_loss":null,...,"per_actor":{"0":{"env_steps":7,...}}}
//
// A line is one JSON object: named numbers in the order they were set, then, when any actor
// reported, "per_actor" with one object of named numbers per actor id. A value that is not
// finite (a NaN loss) is written as null, so every line is valid JSON; it reads back as NaN.
// Integral values are written as integers, others with 6 significant digits. Parse also takes
// the bare nan/inf tokens of logs written before this record existed. A value type;
// thread-compatible.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/util/status.h"

namespace cfsnav::metrics {

class MetricsRecord {
 public:
  // Integral values below this (2^53) are written as exact integers; larger ones are not.
  static constexpr double kExactIntegers = 9007199254740992.0;

  using Values = std::vector<std::pair<std::string, double>>;

  // Sets `name` (replacing an earlier value of that name, keeping its place).
  void Set(std::string_view name, double value);
  void SetActor(uint32_t actor, std::string_view name, double value);

  // The value of `name`; nullopt when the record has none, NaN when it was null.
  std::optional<double> Get(std::string_view name) const;
  std::optional<double> GetActor(uint32_t actor, std::string_view name) const;

  const Values& values() const { return values_; }
  const std::map<uint32_t, Values>& per_actor() const { return per_actor_; }

  // One line of JSON, without the newline.
  std::string ToJson() const;
  // A line as ToJson writes it; the error names the offset and what was found there.
  static Expected<MetricsRecord> Parse(std::string_view line);

 private:
  Values values_;
  std::map<uint32_t, Values> per_actor_;
};

// The last line of a metrics log that parses (a line cut by a crash is passed over); NotFound
// when the file cannot be opened or holds no such line.
Expected<MetricsRecord> ReadLastMetricsRecord(const std::string& path);

}  // namespace cfsnav::metrics
