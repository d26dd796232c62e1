// The learner process (cfsnav-learner):
//
//   DDS transitions --ingest thread--> checks --> rate limiter --> ReplayBuffer
//   trainer (the calling thread): rate limiter admits batch_size samples --> Sample -->
//     SacAgent::Update --> every broadcast_every_updates: policy topic (transient-local), each
//                          version stamped with this start's incarnation (common/dds/wire.h)
//                      --> every checkpoint.every_updates and at shutdown: CheckpointStore
//                      --> with each checkpoint and every replay.persist_period_s: the run
//                          state handed to the persister thread, which writes what replay
//                          gained to <run_dir>/replay (ReplayStore; ingest and training go on)
//                      --> every metrics_every_updates: <run_dir>/metrics.jsonl line (with the
//                          trainer's time profile, learner_seconds_*, and each actor's, seconds_*)
//                      --> with CFS, every mask_every_updates: <run_dir>/cfs_masks.jsonl line
//   DDS actor_status --> Telemetry (latest per actor, last seen), folded into the metrics lines
//   HTTP (dashboard.*): the dashboard page, /metrics, /api/status, /api/history (telemetry.h)
//
// Started on a run directory that holds checkpoints, it resumes from the newest valid one
// (weights, optimisers, update count, policy version; all of them corrupt: StartOptions) and from the newest replay on
// disk (transitions, open episodes, the rate limiter's counters, the last batch per actor). The run totals env_steps,
// episodes and wall_time go on from the largest of the checkpoint's, the replay's and the metrics log's last line, so
// they never go back; `update` goes back to the checkpoint's (the weights after it are lost). Run() returns when `stop`
// is set or learner.max_updates is reached, after joining the ingest thread, checkpointing and persisting.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include "common/checkpoint/checkpoint_store.h"
#include "common/dds/topics.h"
#include "common/metrics/mask_log.h"
#include "common/metrics/metrics_log.h"
#include "common/metrics/validation_log.h"
#include "common/util/logging.h"
#include "common/util/time_profile.h"
#include "config.pb.h"
#include "learner/http/dashboard_server.h"
#include "learner/ingest/ingest.h"
#include "learner/metrics_line.h"
#include "learner/replay/rate_limiter.h"
#include "learner/replay/replay_buffer.h"
#include "learner/replay/replay_store.h"
#include "learner/sac/sac_agent.h"
#include "learner/telemetry.h"

namespace cfsnav::learner {

// How a learner may start on its run directory (cfsnav-learner's flags).
struct StartOptions {
  // When every checkpoint is corrupt: set them aside (<name>.corrupt, kept) and start from
  // update 0. Without it such a run directory is refused (kFailedPrecondition, exit 2) and
  // nothing in it is touched. No effect when a checkpoint reads and verifies.
  bool fresh_over_corrupt = false;
};

class Learner {
 public:
  static Expected<std::unique_ptr<Learner>> Create(const config::Config& config, const std::string& config_text,
                                                   const StartOptions& start = {});
  ~Learner();

  Status Run(const std::atomic<bool>& stop);

  int64_t updates() const { return agent_->updates(); }
  uint64_t policy_version() const { return policy_version_; }
  int dashboard_port() const { return dashboard_ ? dashboard_->port() : 0; }

 private:
  explicit Learner(const config::Config& config);
  Status Resume(const StartOptions& start);
  Status Broadcast();
  Status Checkpoint();
  Status ResumeReplay(int64_t checkpoint_updates);
  void PollStatuses();
  // The run state now, handed to the persister (trainer thread).
  void RequestPersist();
  void PersistLoop();  // the persister thread
  void Report(const sac::UpdateMetrics& m, bool progress_line);
  // The CFS masks' line (common/metrics/mask_log.h) into cfs_masks.jsonl and the dashboard.
  void LogMasks(const sac::UpdateMetrics& m);

  config::Config config_;
  std::string config_text_;
  std::unique_ptr<sac::SacAgent> agent_;
  std::unique_ptr<replay::ReplayBuffer> replay_;
  std::unique_ptr<replay::RateLimiter> limiter_;
  std::unique_ptr<dds::Connection> connection_;
  std::unique_ptr<dds::Subscriber<dds::TransitionBatchMsg>> transitions_;
  std::unique_ptr<dds::Publisher<dds::PolicyMsg>> policy_out_;
  std::unique_ptr<dds::Subscriber<dds::ActorStatusMsg>> statuses_;
  std::unique_ptr<ingest::Ingest> ingest_;
  std::unique_ptr<checkpoint::CheckpointStore> checkpoints_;
  std::unique_ptr<replay::ReplayStore> replay_store_;  // null when replay.persist is off
  std::thread ingest_thread_, persist_thread_;
  std::atomic<bool> ingest_stop_{false};
  std::vector<float> flat_;  // broadcast buffer, re-used
  uint64_t policy_version_ = 0;
  // This start's identity on the policy topic: actors take a restarted learner's policy even
  // though its version (resumed from the checkpoint) is below theirs.
  const dds::LearnerIncarnation incarnation_ = dds::LearnerIncarnation::Draw();
  bool broadcast_yet_ = false;
  LogLimiter status_refusal_log_{std::chrono::seconds(10)};
  uint64_t env_steps_before_resume_ = 0;  // env_steps stays a run total across restarts
  double wall_time_before_resume_ = 0;    // seconds; wall_time too
  int64_t episodes_before_resume_ = -1;   // and episodes; -1: a fresh run
  int64_t restored_transitions_ = 0, restored_at_env_steps_ = 0;
  int64_t sampled_ = 0, sampled_restored_ = 0;  // since the last metrics line
  Mutex persist_mu_;
  CondVar persist_cv_;
  std::optional<replay::RunState> persist_pending_ CFSNAV_GUARDED_BY(persist_mu_);
  bool persist_stop_ CFSNAV_GUARDED_BY(persist_mu_) = false;
  std::optional<replay::PersistReport> persisted_ CFSNAV_GUARDED_BY(persist_mu_);  // the latest that committed
  std::chrono::steady_clock::time_point last_persist_request_;
  std::unique_ptr<Telemetry> telemetry_;
  std::unique_ptr<http::DashboardServer> dashboard_;  // after telemetry_: stops before it goes
  std::optional<metrics::MetricsLog> metrics_log_;
  bool metrics_log_ok_ = true;
  std::optional<metrics::MetricsLog> mask_log_;                // <run_dir>/cfs_masks.jsonl, with CFS
  std::optional<metrics::ValidationLogWatch> validation_log_;  // <run_dir>/eval.jsonl
  // Where the trainer thread's wall time goes since this start (metrics learner_seconds_*):
  // waiting for the rate limiter to admit a batch, sampling it, the SAC update, broadcasts,
  // checkpoints, and metrics, statuses and persist requests.
  enum class Part { kWait, kSample, kUpdate, kBroadcast, kCheckpoint, kReport };
  TimeProfile<Part, 6> profile_;
  std::chrono::steady_clock::time_point started_, last_progress_;
  int64_t updates_at_progress_ = 0;
  uint64_t steps_at_progress_ = 0;
};

}  // namespace cfsnav::learner
