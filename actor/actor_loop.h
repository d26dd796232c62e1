// The actor process's loop: one swarm, a local policy copy, DDS both ways.
//
//   policy topic --newest valid sample--> Policy (learner incarnation and version, fingerprint,
//   |                                      size, CRC checked; a bad one is logged, at most a line
//   |                                      per 10 s, and the old policy kept)
//   SwarmEnv --frames, vector obs--> Policy::Act (uniform random actions for the first
//   |   actor.random_steps swarm steps and until a policy arrives) --> SwarmEnv::Step
//   +--> per-UAV steps (quantised next frame, first frame at episode start)
//        --every actor.steps_per_batch swarm steps--> transitions topic (a full learner blocks
//        the write: retried, never dropped; with no learner reading, the batch and the
//        simulation wait until one does)
//   every actor.status_period_s --> actor_status topic, with the loop's time profile (policy,
//   physics, camera, reward, transport, held back by the learner, other)
//
// Actor K seeds everything with seed + K. Not thread-safe: one loop per process; Run() returns
// when `stop` is set (SIGTERM) after flushing the pending batch.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "actor/env/swarm_env.h"
#include "common/dds/topics.h"
#include "common/dds/wire.h"
#include "common/policy/policy.h"
#include "common/util/logging.h"
#include "common/util/time_profile.h"
#include "config.pb.h"

namespace cfsnav::actor {

class ActorLoop {
 public:
  static Expected<std::unique_ptr<ActorLoop>> Create(const config::Config& config, int actor_id);

  // Runs until `stop` is set, or for max_swarm_steps swarm steps when that is positive.
  Status Run(const std::atomic<bool>& stop, int64_t max_swarm_steps);

  uint64_t policy_version() const { return in_use_.version; }
  int64_t swarm_steps() const { return swarm_steps_; }

 private:
  ActorLoop(const config::Config& config, int actor_id);
  Status PollPolicy();
  void LogRefusal(const std::string& why);  // rate-limited (refusal_log_)
  void ChooseActions(std::vector<float>* actions);
  void Record(const env::StepOutcome& out, const std::vector<float>& actions);
  Status Flush(const std::atomic<bool>& stop);
  Status PublishStatus();
  Status PublishStatusWhenDue();  // every actor.status_period_s, also while a write is held back
  // UAV `uav`'s newest frame, encoded as on the wire (obs::ObservationSpec::Encode).
  void EncodeNewestFrame(int uav, std::vector<uint8_t>* bytes) const;

  config::Config config_;
  int actor_id_;
  std::mt19937_64 rng_;
  std::unique_ptr<env::SwarmEnv> env_;
  std::unique_ptr<policy::Policy> policy_;
  std::vector<float> policy_data_;
  uint64_t fingerprint_ = 0;
  std::size_t policy_size_ = 0;  // parameters a valid broadcast carries
  std::unique_ptr<dds::Connection> connection_;
  std::unique_ptr<dds::Subscriber<dds::PolicyMsg>> policy_in_;
  std::unique_ptr<dds::Publisher<dds::TransitionBatchMsg>> transitions_;
  std::unique_ptr<dds::Publisher<dds::ActorStatusMsg>> status_;
  // The batch being gathered: steps and the frames they own (spans set at Flush()).
  struct PendingStep {
    dds::UavStepMsg step;
    std::vector<uint8_t> first_frame, next_frame;
  };
  std::vector<PendingStep> pending_;
  std::vector<dds::UavStepMsg> wire_steps_;
  std::vector<char> episode_start_;  // per UAV: its next step opens an episode
  std::vector<float> first_vec_;     // per UAV, kVectorObsDim values
  std::vector<std::vector<uint8_t>> first_frame_;
  dds::PolicyInUse in_use_;       // version 0: none yet
  double policy_latency_ms_ = 0;  // publish to applied, of in_use_
  LogLimiter refusal_log_{std::chrono::seconds(10)};
  bool waiting_for_learner_ = false;  // holding a batch: no reader of transitions is matched
  uint64_t seq_ = 0, episode_ = 0, episodes_done_ = 0, uav_steps_ = 0;
  int64_t swarm_steps_ = 0, steps_in_batch_ = 0;
  std::vector<env::UavEpisode> recent_;  // last episodes' metrics, for the status
  std::vector<double> recent_returns_;
  std::vector<double> returns_;  // per UAV, this episode
  std::chrono::steady_clock::time_point last_status_;
  uint64_t uav_steps_at_status_ = 0;
  // Where Run() spends its wall time (the status's seconds_*): kEnvironment is split further
  // by SwarmEnv's own profile; kHeldBack is time a write or the simulation waited on the learner
  // (a write's time beyond its thread's CPU time).
  enum class Part { kPolicy, kEnvironment, kTransport, kHeldBack, kOther };
  TimeProfile<Part, 5> profile_;
};

}  // namespace cfsnav::actor
