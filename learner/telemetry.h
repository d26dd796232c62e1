// What the learner shows of itself while it runs: the actors it hears from (their latest
// status and when it came: live while seen within actor_timeout, else lost; forgotten when
// silent for forget_after, and at most max_actors of them, the least recently seen going
// first; a status that fails dds::CheckActorStatus is refused and counted), the metrics
// lines it reported (the last 2000, for the dashboard's charts), the CFS mask lines (the last
// 1000, for its mask image), and the Prometheus registry (learner/http/dashboard_server.h
// serves them).
//
//   trainer thread: OnActorStatus (each status taken), OnUpdate (each update's duration),
//                   OnReport (each metrics record and the values in it), OnMasks
//   HTTP threads:   StatusJson, HistoryJson, MaskHistoryJson, RefreshActorGauges, registry()
// Thread-safe (one mutex for the actor table and the history; the registry's own atomics).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "common/dds/messages.h"
#include "common/metrics/metrics_record.h"
#include "common/metrics/registry.h"
#include "common/util/mutex.h"
#include "learner/ingest/ingest.h"

namespace cfsnav::learner {

// The numbers of one metrics line, for the registry.
struct ReportValues {
  int64_t update = 0;
  uint64_t env_steps = 0, policy_version = 0;
  int64_t replay_size = 0;
  double critic_loss = 0, actor_loss = 0, reconstruction_loss = 0, alpha = 0, entropy = 0, q_mean = 0;
  double success_rate = 0, spl = 0, episode_return = 0;
  std::vector<std::pair<std::string, double>> cfs_zero_fraction;  // per CFS layer
  ingest::IngestCounters ingest;
};

struct TelemetryOptions {
  std::chrono::milliseconds actor_timeout{5000};    // live while seen within it
  std::chrono::milliseconds forget_after{3600000};  // listed, lost, until silent this long
  std::size_t max_actors = 1024;                    // in the table and the per-actor gauges
  int64_t replay_capacity = 0;
  // This learner's (common/dds/wire.h), which each actor's policy is compared with.
  uint64_t learner_incarnation = 0;
};

class Telemetry {
 public:
  explicit Telemetry(const TelemetryOptions& options);

  // kInvalidArgument (naming the field) for a status dds::CheckActorStatus refuses: not kept,
  // counted in cfsnav_actor_status_refused_total.
  Status OnActorStatus(const dds::ActorStatusMsg& status);
  void OnUpdate(double seconds);
  // `record` is kept as its JSON line (valid JSON whatever its values: common/metrics).
  void OnReport(const metrics::MetricsRecord& record, const ReportValues& values);
  // A line of the CFS masks' log (common/metrics/mask_log.h), kept as its JSON.
  void OnMasks(int64_t update, const metrics::MetricsRecord& record);

  // Episodes the actors finished over the run, all learner sessions together: `before` (what
  // earlier sessions counted, from the checkpoint or replay) plus what each actor's own count
  // grew by while this learner heard from it (an actor that restarted counts from 0 again). In
  // a resumed run an actor's first status only sets where its count starts: what it had done
  // was counted before. Call before the first status.
  void ResumeEpisodes(int64_t before);
  int64_t EpisodesTotal() const;

  // The latest status of every actor heard from (live or not); how many are live.
  std::map<uint32_t, dds::ActorStatusMsg> Actors() const;
  int LiveActors() const;
  // {"status": <latest metrics line or null>, "updates_per_s", "env_steps_per_s",
  //  "learner_incarnation": "<16 hex digits>",
  //  "actors": [{"id", "host", "state": "live"|"lost", "last_seen_s", ..., "policy_incarnation",
  //              "policy_of_this_learner": whether it acts on this learner's policy}]}
  std::string StatusJson() const;
  // The kept metrics lines with update > since, as a JSON list.
  std::string HistoryJson(int64_t since) const;
  // The kept mask lines with update > since, as a JSON list.
  std::string MaskHistoryJson(int64_t since) const;
  // Per-actor liveness and last-seen gauges, as of now (before a scrape).
  void RefreshActorGauges();
  const metrics::Registry& registry() const { return registry_; }

 private:
  struct Seen {
    dds::ActorStatusMsg status;
    std::chrono::steady_clock::time_point at;
  };
  using Lines = std::deque<std::pair<int64_t, std::string>>;  // (update, line)
  static constexpr std::size_t kHistory = 2000, kMaskHistory = 1000;
  static void Keep(Lines* lines, std::size_t most, int64_t update, std::string line);
  static std::string LinesAfter(const Lines& lines, int64_t since);
  bool Live(const Seen& seen, std::chrono::steady_clock::time_point now) const;  // seen within actor_timeout_
  // Drops the actors silent for forget_after, then the least recently seen beyond max_actors,
  // with their per-actor gauges.
  void Forget(std::chrono::steady_clock::time_point now) CFSNAV_REQUIRES(mu_);

  const TelemetryOptions options_;
  metrics::Registry registry_;
  metrics::Histogram* update_seconds_;
  mutable Mutex mu_;
  std::map<uint32_t, Seen> actors_ CFSNAV_GUARDED_BY(mu_);
  int64_t episodes_total_ CFSNAV_GUARDED_BY(mu_) = 0;
  bool resumed_ CFSNAV_GUARDED_BY(mu_) = false;
  Lines history_ CFSNAV_GUARDED_BY(mu_);
  Lines mask_history_ CFSNAV_GUARDED_BY(mu_);
  struct Point {
    double seconds = 0, update = 0, env_steps = 0;
  };
  Point previous_ CFSNAV_GUARDED_BY(mu_), latest_ CFSNAV_GUARDED_BY(mu_);  // the last two reports, for the rates
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace cfsnav::learner
