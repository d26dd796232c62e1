// One line of the learner's metrics log from what the trainer knows when it reports: the
// update's metrics, the ingest counters, the actors' latest statuses and the run's totals.
// Every value is named by common/metrics/training_keys.h; the same numbers also come back as
// the ReportValues the telemetry's registry takes. Pure; thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/dds/messages.h"
#include "common/metrics/metrics_record.h"
#include "common/metrics/validation_log.h"
#include "learner/ingest/ingest.h"
#include "learner/replay/replay_store.h"
#include "learner/sac/sac_agent.h"
#include "learner/telemetry.h"

namespace cfsnav::learner {

struct TrainerTotals {
  int64_t updates = 0;     // done, this one included
  double wall_time = 0;    // seconds, the run's over every session
  uint64_t env_steps = 0;  // the run's
  uint64_t policy_version = 0;
  int64_t replay_size = 0, replay_capacity = 0;
  int64_t replay_restored = 0;                     // transitions restored at this start
  int64_t replay_restored_at_env_steps = 0;        // the run's env steps when they were written
  double sampled_restored_fraction = 0;            // of the transitions sampled since the last line
  std::optional<replay::PersistReport> persisted;  // the newest commit of replay to disk
  int live_actors = 0;
  int64_t episodes = 0;  // the run's
  // The trainer thread's time since this start, by part: ("wait", seconds), ...
  std::vector<std::pair<std::string, double>> trainer_seconds;
  std::optional<metrics::ValidationResult> validation;  // the newest
};

struct MetricsLine {
  metrics::MetricsRecord record;
  ReportValues values;
};

MetricsLine MakeMetricsLine(const sac::UpdateMetrics& update, const ingest::IngestCounters& ingest,
                            const std::map<uint32_t, dds::ActorStatusMsg>& actors, const TrainerTotals& totals);

}  // namespace cfsnav::learner
