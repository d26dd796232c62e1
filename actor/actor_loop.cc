#include "actor/actor_loop.h"

#include <unistd.h>

#include <spdlog/spdlog.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "actor/env/render/cameras_for_config.h"
#include "common/metrics/episode_outcome.h"

namespace cfsnav::actor {
namespace {

using namespace std::chrono_literals;

constexpr std::size_t kRecentEpisodes = 32;  // UAV episodes behind the status means

}  // namespace

ActorLoop::ActorLoop(const config::Config& config, int actor_id)
    : config_(config), actor_id_(actor_id), rng_(config.seed() + static_cast<uint64_t>(actor_id)) {}

Expected<std::unique_ptr<ActorLoop>> ActorLoop::Create(const config::Config& config, int actor_id) {
  std::unique_ptr<ActorLoop> a(new ActorLoop(config, actor_id));
  CFSNAV_ASSIGN_OR_RETURN(a->env_, env::SwarmEnv::Create(config, config.seed(), env::render::CamerasForConfig(config)));
  a->policy_ = std::make_unique<policy::Policy>(policy::ActorPolicySpec(config));
  a->policy_->Init(config.seed() + static_cast<uint64_t>(actor_id));
  a->fingerprint_ = a->policy_->fingerprint();
  a->policy_size_ = static_cast<std::size_t>(nn::ParameterCount(a->policy_->Parameters()));
  CFSNAV_ASSIGN_OR_RETURN(a->connection_, dds::Connection::Open(config.transport(), dds::ActorPartition(actor_id)));
  CFSNAV_ASSIGN_OR_RETURN(a->transitions_,
                          dds::Publisher<dds::TransitionBatchMsg>::Create(a->connection_.get(), actor_id));
  CFSNAV_ASSIGN_OR_RETURN(a->policy_in_, dds::Subscriber<dds::PolicyMsg>::Create(a->connection_.get()));
  CFSNAV_ASSIGN_OR_RETURN(a->status_, dds::Publisher<dds::ActorStatusMsg>::Create(a->connection_.get()));
  return a;
}

void ActorLoop::EncodeNewestFrame(int uav, std::vector<uint8_t>* bytes) const {
  const obs::ObservationSpec& o = env_->spec().observation;
  const std::size_t newest = (static_cast<std::size_t>(uav) * o.frames + o.frames - 1) * o.Pixels();
  bytes->resize(o.FrameBytes());
  o.Encode(std::span<const float>(env_->frames()).subspan(newest, o.Pixels()), *bytes);
}

void ActorLoop::LogRefusal(const std::string& why) {
  int64_t held_back = 0;
  if (!refusal_log_.Allow(std::chrono::steady_clock::now(), &held_back)) return;
  spdlog::warn("refused {}; keeping version {} of learner incarnation {}{}", why, in_use_.version,
               dds::IncarnationName(in_use_.incarnation.id), LogLimiter::HeldBackNote(held_back));
}

Status ActorLoop::PollPolicy() {
  auto taken = policy_in_->Take(0ms, 4, [&](const dds::PolicyMsg& msg) {
    const int64_t now = dds::UnixNanosNow();
    // Order first: a repeat (kFailedPrecondition, the normal re-delivery) costs no CRC.
    Status ok = dds::CheckPolicySuccession(msg, in_use_, config_.actor().max_policy_versions_per_s(), now);
    if (ok.code() == StatusCode::kFailedPrecondition) return;
    if (ok.ok()) ok = dds::CheckPolicy(msg, fingerprint_, policy_size_);
    if (ok.ok()) {
      ok = policy_->LoadFlat(msg.data, msg.fingerprint, static_cast<int64_t>(msg.learner_step))
               .WithContext("policy version " + std::to_string(msg.version));
    }
    if (!ok.ok()) return LogRefusal(ok.message());
    if (msg.incarnation != in_use_.incarnation.id) {
      spdlog::info("policy of learner incarnation {}: version {} (learner step {}){}",
                   dds::IncarnationName(msg.incarnation), msg.version, msg.learner_step,
                   in_use_.incarnation.id == 0 ? ""
                                               : ", after " + dds::IncarnationName(in_use_.incarnation.id) +
                                                     "'s version " + std::to_string(in_use_.version));
    }
    in_use_ = {{msg.incarnation, msg.incarnation_started_unix_ns}, msg.version, now};
    // In double: a sender's clock is any int64, and their difference may not fit one.
    policy_latency_ms_ = (static_cast<double>(now) - static_cast<double>(msg.published_unix_ns)) / 1e6;
  });
  if (!taken.ok() && taken.status().code() != StatusCode::kDeadlineExceeded) return taken.status();
  return Status::Ok();
}

void ActorLoop::ChooseActions(std::vector<float>* actions) {
  const int n = env_->num_uavs();
  actions->resize(static_cast<std::size_t>(n) * policy::kActionDim);
  if (in_use_.version == 0 || swarm_steps_ < config_.actor().random_steps()) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (float& a : *actions) a = u(rng_);
    return;
  }
  policy_->ActOnSwarm(env_->frames(), env_->vector_obs(), n, /*deterministic=*/false, &rng_, actions);
}

void ActorLoop::Record(const env::StepOutcome& out, const std::vector<float>& actions) {
  constexpr int kVec = obs::kVectorObsDim, kAct = obs::kActionDim;
  for (int i = 0; i < env_->num_uavs(); ++i) {
    if (!out.was_active[i]) continue;
    PendingStep p;
    p.step.uav = static_cast<uint16_t>(i);
    p.step.episode_start = episode_start_[i] != 0;
    if (p.step.episode_start) {
      p.first_frame = first_frame_[i];
      std::copy_n(&first_vec_[kVec * i], kVec, p.step.first_vec.begin());
    }
    std::copy_n(&actions[kAct * i], kAct, p.step.action.begin());
    p.step.reward = out.reward[i];
    p.step.terminal = out.arrived[i] || out.failed[i];
    p.step.truncated = out.truncated[i];
    std::copy_n(&env_->vector_obs()[kVec * i], kVec, p.step.next_vec.begin());
    EncodeNewestFrame(i, &p.next_frame);
    pending_.push_back(std::move(p));
    episode_start_[i] = 0;
    returns_[i] += out.reward[i];
    ++uav_steps_;
  }
}

Status ActorLoop::Flush(const std::atomic<bool>& stop) {
  steps_in_batch_ = 0;
  if (pending_.empty()) return Status::Ok();
  wire_steps_.clear();
  for (PendingStep& p : pending_) {
    dds::UavStepMsg s = p.step;
    s.first_frame = p.first_frame;
    s.next_frame = p.next_frame;
    wire_steps_.push_back(s);
  }
  const obs::ObservationSpec& o = env_->spec().observation;
  dds::TransitionBatchMsg batch;
  batch.actor_id = static_cast<uint32_t>(actor_id_);
  batch.seq = seq_++;
  batch.policy_version = in_use_.version;
  batch.height = static_cast<uint16_t>(o.height);
  batch.width = static_cast<uint16_t>(o.width);
  batch.depth_bits = static_cast<uint8_t>(o.depth_bits);
  batch.steps = wire_steps_;
  // Backpressure: a full learner blocks the write; keep the batch and try again. With no
  // learner reading (not started yet, restarting, or cut off by the network) a write would be
  // dropped: hold the batch, and the simulation with it, until one reads again.
  while (true) {
    CFSNAV_ASSIGN_OR_RETURN(const int readers, transitions_->Matched());
    if (readers == 0) {
      if (stop) {
        spdlog::warn("stopping with an unsent batch of {} steps (no learner reads them)", wire_steps_.size());
        break;
      }
      if (!waiting_for_learner_)
        spdlog::info("no learner reads transitions: holding batch {} until one does", batch.seq);
      waiting_for_learner_ = true;
      CFSNAV_RETURN_IF_ERROR(PublishStatusWhenDue());
      CFSNAV_RETURN_IF_ERROR(PollPolicy());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      profile_.Lap(Part::kHeldBack);
      continue;
    }
    if (waiting_for_learner_) spdlog::info("a learner reads transitions again: sending batch {}", batch.seq);
    waiting_for_learner_ = false;
    profile_.Lap(Part::kTransport);
    // A full learner blocks a reliable write up to transport.max_blocking_time_ms: the write's
    // CPU time is transport, the rest of it was held back.
    const double cpu_before = ThreadCpuSeconds();
    const Status s = transitions_->Write(batch);
    profile_.Lap(Part::kTransport, ThreadCpuSeconds() - cpu_before, Part::kHeldBack);
    if (s.ok()) break;
    if (s.code() != StatusCode::kDeadlineExceeded) return s;
    if (stop) {
      spdlog::warn("stopping with an unsent batch of {} steps (the learner is not taking them)", wire_steps_.size());
      break;
    }
    spdlog::debug("transitions write timed out; retrying");
    // Held back by the learner is not lost: keep reporting while waiting.
    CFSNAV_RETURN_IF_ERROR(PublishStatusWhenDue());
    profile_.Lap(Part::kHeldBack);
  }
  pending_.clear();
  return Status::Ok();
}

Status ActorLoop::PublishStatusWhenDue() {
  const auto period = std::chrono::duration<double>(config_.actor().status_period_s());
  return std::chrono::steady_clock::now() - last_status_ >= period ? PublishStatus() : Status::Ok();
}

Status ActorLoop::PublishStatus() {
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - last_status_).count();
  dds::ActorStatusMsg s;
  s.actor_id = static_cast<uint32_t>(actor_id_);
  char host[256] = {};
  ::gethostname(host, sizeof(host) - 1);
  s.host = host;
  s.env_steps = uav_steps_;
  s.episodes = episodes_done_;
  s.steps_per_second = seconds > 0 ? static_cast<double>(uav_steps_ - uav_steps_at_status_) / seconds : 0.0;
  s.policy_version = in_use_.version;
  s.policy_incarnation = in_use_.incarnation.id;
  s.policy_latency_ms = policy_latency_ms_;
  const env::MetricsSummary m = env::Summarise(recent_);
  s.success_rate = m.success_rate;
  s.spl = m.spl;
  s.extra_distance = m.extra_distance_mean;
  s.average_speed = m.speed_mean;
  for (int k = 0; k < metrics::kEndingCount; ++k) s.ending_rate[k] = m.rate(metrics::kEndings[k]);
  double total = 0;
  for (double r : recent_returns_) total += r;
  s.episode_return = recent_returns_.empty() ? 0.0 : total / static_cast<double>(recent_returns_.size());
  const env::SwarmEnv::Profile& e = env_->profile();
  using EnvPart = env::SwarmEnv::Part;
  s.seconds.policy = profile_.seconds(Part::kPolicy);
  s.seconds.physics = e.seconds(EnvPart::kPhysics);
  s.seconds.camera = e.seconds(EnvPart::kCamera);
  s.seconds.reward = e.seconds(EnvPart::kReward);
  s.seconds.transport = profile_.seconds(Part::kTransport);
  s.seconds.held_back = profile_.seconds(Part::kHeldBack);
  // Every SwarmEnv call lies inside a kEnvironment lap, so its parts fit in it; the rest of it
  // (episode draws, the calls' own overhead) counts as other.
  s.seconds.other =
      profile_.seconds(Part::kOther) +
      std::max(0.0, profile_.seconds(Part::kEnvironment) - s.seconds.physics - s.seconds.camera - s.seconds.reward);
  last_status_ = now;
  uav_steps_at_status_ = uav_steps_;
  return status_->Write(s);
}

Status ActorLoop::Run(const std::atomic<bool>& stop, int64_t max_swarm_steps) {
  const int n = env_->num_uavs();
  const auto start_episode = [&]() -> Status {
    CFSNAV_RETURN_IF_ERROR(env_->Reset(rng_()));
    ++episode_;
    episode_start_.assign(n, 1);
    first_vec_ = env_->vector_obs();
    first_frame_.resize(n);
    for (int i = 0; i < n; ++i) EncodeNewestFrame(i, &first_frame_[i]);
    returns_.assign(n, 0.0);
    return Status::Ok();
  };
  profile_ = {};
  CFSNAV_RETURN_IF_ERROR(start_episode());
  profile_.Lap(Part::kEnvironment);
  last_status_ = std::chrono::steady_clock::now();
  std::vector<float> actions;
  while (!stop && (max_swarm_steps <= 0 || swarm_steps_ < max_swarm_steps)) {
    CFSNAV_RETURN_IF_ERROR(PollPolicy());
    ChooseActions(&actions);
    profile_.Lap(Part::kPolicy);
    CFSNAV_ASSIGN_OR_RETURN(const env::StepOutcome out, env_->Step(actions));
    profile_.Lap(Part::kEnvironment);
    Record(out, actions);
    profile_.Lap(Part::kTransport);
    ++swarm_steps_;
    if (++steps_in_batch_ >= config_.actor().steps_per_batch()) CFSNAV_RETURN_IF_ERROR(Flush(stop));
    if (out.episode_over) {
      ++episodes_done_;
      for (int i = 0; i < n; ++i) {
        recent_.push_back(env_->metrics()[i]);
        recent_returns_.push_back(returns_[i]);
      }
      while (recent_.size() > kRecentEpisodes) {
        recent_.erase(recent_.begin());
        recent_returns_.erase(recent_returns_.begin());
      }
      profile_.Lap(Part::kOther);
      CFSNAV_RETURN_IF_ERROR(start_episode());
      profile_.Lap(Part::kEnvironment);
    }
    CFSNAV_RETURN_IF_ERROR(PublishStatusWhenDue());
    profile_.Lap(Part::kOther);
  }
  CFSNAV_RETURN_IF_ERROR(Flush(stop));
  return PublishStatus();
}

}  // namespace cfsnav::actor
