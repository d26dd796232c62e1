#include "learner/learner.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "common/dds/wire.h"
#include "common/metrics/metrics_record.h"
#include "common/metrics/run_layout.h"
#include "common/metrics/training_keys.h"
#include "common/policy/policy_spec.h"
#include "common/util/atomic_file.h"
#include "common/util/memory.h"

namespace cfsnav::learner {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

double Seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

Learner::Learner(const config::Config& config) : config_(config) {}

Learner::~Learner() {
  if (dashboard_) dashboard_->Stop();
  ingest_stop_ = true;
  if (limiter_) limiter_->Close();
  if (ingest_thread_.joinable()) ingest_thread_.join();  // joins the ingest thread
  {
    MutexLock lock(&persist_mu_);
    persist_stop_ = true;
    persist_cv_.NotifyAll();
  }
  if (persist_thread_.joinable()) persist_thread_.join();
}

Expected<std::unique_ptr<Learner>> Learner::Create(const config::Config& c, const std::string& config_text,
                                                   const StartOptions& start) {
  std::unique_ptr<Learner> l(new Learner(c));
  l->config_text_ = config_text;
  const obs::ObservationSpec observation = obs::ObservationSpec::FromConfig(c.camera());
  const replay::ReplayOptions replay_options{.capacity = c.replay().capacity(), .observation = observation};
  const replay::ReplayStoreOptions store_options{
      .run_dir = c.learner().run_dir(),
      .keep_manifests = c.checkpoint().keep_last(),
      .disk_budget_bytes = int64_t{c.replay().persist_disk_budget_mb()} * 1000000};
  const auto gib = [](int64_t b) { return std::to_string(static_cast<double>(b) / (1 << 30)).substr(0, 5) + " GiB"; };
  // A clear error now rather than an OOM kill hours in, when replay fills.
  const int64_t need = replay::ReplayBuffer::BytesAtCapacity(replay_options) +
                       (c.replay().persist()
                            ? replay::ReplayStore::WorkingBytes(replay_options, store_options.segment_transitions)
                            : 0),
                available = AvailableMemoryBytes();
  if (available > 0 && need > available) {
    return InvalidArgument("replay.capacity = " + std::to_string(c.replay().capacity()) + ": replay needs " +
                           gib(need) + " at capacity (" + std::to_string(observation.width) + "x" +
                           std::to_string(observation.height) + " frames of " + std::to_string(observation.depth_bits) +
                           " bits), only " + gib(available) +
                           " of memory is available; lower replay.capacity or the image size");
  }
  if (c.replay().persist()) {
    l->replay_store_ = std::make_unique<replay::ReplayStore>(store_options);
    // And a full disk now rather than a replay that stops persisting when it fills: the files
    // hold at most the buffer's bytes (compression only makes them smaller), or the budget.
    int64_t disk_need = replay::ReplayBuffer::BytesAtCapacity(replay_options);
    if (store_options.disk_budget_bytes > 0) disk_need = std::min(disk_need, store_options.disk_budget_bytes);
    disk_need -= l->replay_store_->DiskBytes();
    const int64_t free_disk = FreeDiskBytes(c.learner().run_dir());
    if (free_disk >= 0 && disk_need > free_disk) {
      return InvalidArgument("replay.persist_disk_budget_mb = " + std::to_string(c.replay().persist_disk_budget_mb()) +
                             ": the replay files may take " + gib(disk_need) + " more, only " + gib(free_disk) +
                             " is free on " + c.learner().run_dir() +
                             "; set a budget that fits, lower replay.capacity, or replay.persist: false");
    }
  }
  l->agent_ = std::make_unique<sac::SacAgent>(policy::PolicySpecFromConfig(c), sac::SacOptionsFromConfig(c), c.seed());
  l->replay_ = std::make_unique<replay::ReplayBuffer>(replay_options);
  l->limiter_ = std::make_unique<replay::RateLimiter>(replay::RateLimiterOptions{
      c.replay().samples_per_insert(), c.replay().min_size_to_sample(), c.replay().error_buffer()});
  CFSNAV_ASSIGN_OR_RETURN(l->connection_, dds::Connection::Open(c.transport(), "learner"));
  CFSNAV_ASSIGN_OR_RETURN(l->transitions_, dds::Subscriber<dds::TransitionBatchMsg>::Create(l->connection_.get()));
  CFSNAV_ASSIGN_OR_RETURN(l->policy_out_, dds::Publisher<dds::PolicyMsg>::Create(l->connection_.get()));
  CFSNAV_ASSIGN_OR_RETURN(l->statuses_, dds::Subscriber<dds::ActorStatusMsg>::Create(l->connection_.get()));
  const dds::BatchExpectation expect{observation,
                                     static_cast<uint32_t>(c.env().num_uavs() * c.actor().steps_per_batch()),
                                     static_cast<uint32_t>(c.env().num_uavs()), obs::TransitionBounds::FromConfig(c)};
  l->ingest_ = std::make_unique<ingest::Ingest>(l->transitions_.get(), l->replay_.get(), l->limiter_.get(), expect);
  l->checkpoints_ = std::make_unique<checkpoint::CheckpointStore>(c.learner().run_dir(), c.checkpoint().keep_last());
  CFSNAV_RETURN_IF_ERROR(l->Resume(start));
  // An actor is lost after three missed statuses (at least 5 s: a held-back write delays one).
  const auto timeout =
      std::chrono::milliseconds(static_cast<int64_t>(std::max(5.0, 3.0 * c.actor().status_period_s()) * 1000));
  l->telemetry_ = std::make_unique<Telemetry>(TelemetryOptions{
      .actor_timeout = timeout,
      .forget_after = std::chrono::milliseconds(static_cast<int64_t>(c.learner().forget_actor_after_s() * 1000)),
      .max_actors = static_cast<std::size_t>(c.learner().max_actors()),
      .replay_capacity = c.replay().capacity(),
      .learner_incarnation = l->incarnation_.id});
  if (l->episodes_before_resume_ >= 0) l->telemetry_->ResumeEpisodes(l->episodes_before_resume_);
  if (c.dashboard().enabled()) {
    Telemetry* t = l->telemetry_.get();
    l->dashboard_ = std::make_unique<http::DashboardServer>(
        http::DashboardSources{&t->registry(), [t] { t->RefreshActorGauges(); }, [t] { return t->StatusJson(); },
                               [t](int64_t since) { return t->HistoryJson(since); },
                               [t](int64_t since) { return t->MaskHistoryJson(since); }});
    CFSNAV_RETURN_IF_ERROR(l->dashboard_->Start(c.dashboard()));
    spdlog::info("dashboard at http://{}:{}/ (metrics at /metrics)", c.dashboard().bind_address(),
                 l->dashboard_->port());
  }
  const std::string metrics = metrics::MetricsLogPath(c.learner().run_dir());
  CFSNAV_ASSIGN_OR_RETURN(l->metrics_log_, metrics::MetricsLog::Open(metrics));
  l->validation_log_.emplace(metrics::ValidationLogPath(c.learner().run_dir()));
  if (c.network().cfs().enabled() && c.learner().mask_every_updates() > 0) {
    CFSNAV_ASSIGN_OR_RETURN(l->mask_log_, metrics::MetricsLog::Open(metrics::MaskLogPath(c.learner().run_dir())));
  }
  return l;
}

void Learner::LogMasks(const sac::UpdateMetrics& m) {
  metrics::MaskSnapshot snapshot{.update = m.update + 1, .masks = {}};
  for (const policy::CfsMaskStats& s : m.cfs_masks) {
    snapshot.masks.push_back({s.name, std::vector<double>(s.mask.begin(), s.mask.end())});
  }
  if (snapshot.masks.empty()) return;  // no actor update yet
  const metrics::MetricsRecord record = metrics::MaskRecord(snapshot);
  telemetry_->OnMasks(snapshot.update, record);
  // A full disk: the line is lost and training goes on, as for metrics.jsonl (which says so).
  if (const Status appended = mask_log_->Append(record); !appended.ok() && metrics_log_ok_) {
    spdlog::warn("{}", appended.message());
  }
}

Status Learner::Resume(const StartOptions& start) {
  auto payload = checkpoints_->LoadNewestValid();
  if (!payload.ok() && payload.status().code() == StatusCode::kDataLoss) {
    // Starting fresh here would write low-numbered checkpoints that keep-last deletes at once as
    // the oldest, beside the corrupt ones; and the run's weights may still be recoverable.
    if (!start.fresh_over_corrupt) {
      return FailedPrecondition(payload.status().message() +
                                ". Nothing was changed; to start from update 0 anyway, --fresh sets them aside "
                                "as <name>.corrupt");
    }
    CFSNAV_ASSIGN_OR_RETURN(const std::vector<std::string> moved, checkpoints_->SetAsideCorrupt());
    for (const std::string& file : moved) spdlog::warn("--fresh: set aside {}", file);
    spdlog::info("every checkpoint in {} was corrupt: starting fresh", checkpoints_->directory());
  } else if (!payload.ok()) {
    if (payload.status().code() != StatusCode::kNotFound) return payload.status();
    spdlog::info("no checkpoint in {}: starting fresh", checkpoints_->directory());
  } else {
    CFSNAV_RETURN_IF_ERROR(agent_->LoadState(*payload).WithContext("resuming from " + checkpoints_->directory()));
    policy_version_ = static_cast<uint64_t>(payload->policy_version());
    env_steps_before_resume_ = static_cast<uint64_t>(payload->env_steps());
    wall_time_before_resume_ = payload->wall_time_s();
    episodes_before_resume_ = payload->episodes();
    spdlog::info("resumed from checkpoint at update {} (policy version {}, env steps {})", agent_->updates(),
                 policy_version_, env_steps_before_resume_);
  }
  CFSNAV_RETURN_IF_ERROR(ResumeReplay(payload.ok() ? payload->updates() : 0));
  // The metrics log may have gone further than either before the crash: the totals never go back.
  const auto last = metrics::ReadLastMetricsRecord(metrics::MetricsLogPath(config_.learner().run_dir()));
  if (last.ok()) {
    const auto at_least = [&](std::string_view name, auto* total) {
      const auto v = last->Get(name);
      if (v && std::isfinite(*v)) *total = std::max(*total, static_cast<std::decay_t<decltype(*total)>>(*v));
    };
    at_least(metrics::training::kEnvSteps, &env_steps_before_resume_);
    at_least(metrics::training::kWallTime, &wall_time_before_resume_);
    episodes_before_resume_ = std::max<int64_t>(episodes_before_resume_, 0);
    at_least(metrics::training::kEpisodes, &episodes_before_resume_);
  }
  if (episodes_before_resume_ >= 0) {
    spdlog::info("run totals go on from env steps {}, episodes {}, wall time {:.1f} s", env_steps_before_resume_,
                 episodes_before_resume_, wall_time_before_resume_);
  }
  return Status::Ok();
}

Status Learner::ResumeReplay(int64_t checkpoint_updates) {
  if (replay_store_ == nullptr) return Status::Ok();
  auto restored = replay_store_->Restore(replay_.get());
  if (!restored.ok()) {
    if (restored.status().code() == StatusCode::kNotFound) {
      spdlog::info("replay starts empty: {}", restored.status().message());
    } else {
      spdlog::warn("replay starts empty: {}", restored.status().message());
    }
    return Status::Ok();
  }
  for (const std::string& problem : restored->problems) spdlog::warn("replay: {}", problem);
  const replay::RunState& s = restored->state;
  restored_transitions_ = restored->transitions;
  restored_at_env_steps_ = s.env_steps;
  limiter_->Restore(replay_->size(), s.limiter_inserts, s.limiter_samples, config_.sac().batch_size());
  ingest_->ResumeSeqs(s.last_seq);
  env_steps_before_resume_ =
      std::max(env_steps_before_resume_, static_cast<uint64_t>(std::max<int64_t>(0, s.env_steps)));
  wall_time_before_resume_ = std::max(wall_time_before_resume_, s.wall_time_s);
  episodes_before_resume_ = std::max(episodes_before_resume_, s.episodes);
  spdlog::info(
      "replay restored from {} (written at update {}, the checkpoint's is {}): {} transitions, {} frames, {} open "
      "episodes; sampling {}",
      restored->manifest, restored->manifest_updates, checkpoint_updates, restored->transitions, restored->frames,
      restored->open_episodes,
      replay_->size() >= config_.replay().min_size_to_sample() ? "resumes at once"
                                                               : "waits to refill min_size_to_sample");
  return Status::Ok();
}

Status Learner::Broadcast() {
  nn::FlattenValues(agent_->PolicyParameters(), &flat_);
  ++policy_version_;
  if (!broadcast_yet_) {
    spdlog::info("first broadcast of learner incarnation {}: policy version {} at update {}",
                 dds::IncarnationName(incarnation_.id), policy_version_, agent_->updates());
    broadcast_yet_ = true;
  }
  return policy_out_->Write(dds::PackPolicy(incarnation_, policy_version_, static_cast<uint64_t>(agent_->updates()),
                                            nn::Fingerprint(agent_->PolicyParameters()), flat_));
}

Status Learner::Checkpoint() {
  checkpoint::Payload p;
  agent_->SaveState(&p);
  p.set_policy_version(static_cast<int64_t>(policy_version_));
  p.set_env_steps(static_cast<int64_t>(env_steps_before_resume_ + ingest_->counters().steps));
  p.set_wall_time_s(wall_time_before_resume_ + Seconds(std::chrono::steady_clock::now() - started_));
  p.set_episodes(telemetry_->EpisodesTotal());
  p.set_config_text(config_text_);
  const Status s = checkpoints_->Write(p);
  // A full disk: the previous checkpoints are intact and training goes on.
  if (!s.ok()) spdlog::error("checkpoint at update {} failed: {}", agent_->updates(), s.message());
  RequestPersist();
  return Status::Ok();
}

void Learner::RequestPersist() {
  last_persist_request_ = std::chrono::steady_clock::now();
  if (replay_store_ == nullptr) return;
  replay::RunState state;
  state.updates = agent_->updates();
  state.env_steps = static_cast<int64_t>(env_steps_before_resume_ + ingest_->counters().steps);
  state.episodes = telemetry_->EpisodesTotal();
  state.wall_time_s = wall_time_before_resume_ + Seconds(last_persist_request_ - started_);
  state.limiter_inserts = limiter_->inserts();
  state.limiter_samples = limiter_->samples();
  state.last_seq = ingest_->LastSeqs();
  MutexLock lock(&persist_mu_);
  persist_pending_ = std::move(state);  // a persist still running: the newest request replaces the waiting one
  persist_cv_.NotifyAll();
}

void Learner::PersistLoop() {
  for (;;) {
    replay::RunState state;
    {
      MutexLock lock(&persist_mu_);
      while (!persist_pending_ && !persist_stop_) persist_cv_.Wait(&persist_mu_);
      if (!persist_pending_) return;
      state = std::move(*persist_pending_);
      persist_pending_.reset();
    }
    auto report = replay_store_->Persist(*replay_, state);
    if (!report.ok()) {
      // A full disk: the replay on disk stays as the last commit left it; training goes on.
      spdlog::error("replay persist at update {} failed: {}", state.updates, report.status().message());
      continue;
    }
    MutexLock lock(&persist_mu_);
    persisted_ = *report;
  }
}

void Learner::PollStatuses() {
  (void)statuses_->Take(0ms, 64, [&](const dds::ActorStatusMsg& s) {
    const Status kept = telemetry_->OnActorStatus(s);
    int64_t held_back = 0;
    if (!kept.ok() && status_refusal_log_.Allow(std::chrono::steady_clock::now(), &held_back)) {
      spdlog::warn("refused {}{}", kept.message(), LogLimiter::HeldBackNote(held_back));
    }
  });
}

void Learner::Report(const sac::UpdateMetrics& m, bool progress_line) {
  const auto now = std::chrono::steady_clock::now();
  const ingest::IngestCounters in = ingest_->counters();
  TrainerTotals totals;
  totals.updates = m.update + 1;
  totals.wall_time = wall_time_before_resume_ + Seconds(now - started_);
  totals.env_steps = env_steps_before_resume_ + in.steps;
  totals.policy_version = policy_version_;
  totals.replay_size = replay_->size();
  totals.replay_capacity = config_.replay().capacity();
  totals.replay_restored = restored_transitions_;
  totals.replay_restored_at_env_steps = restored_at_env_steps_;
  totals.sampled_restored_fraction =
      sampled_ > 0 ? static_cast<double>(sampled_restored_) / static_cast<double>(sampled_) : 0.0;
  sampled_ = sampled_restored_ = 0;
  if (replay_store_ != nullptr) {
    MutexLock lock(&persist_mu_);
    totals.persisted = persisted_;
  }
  totals.live_actors = telemetry_->LiveActors();
  totals.episodes = telemetry_->EpisodesTotal();
  const std::pair<const char*, Part> parts[] = {
      {"wait", Part::kWait},           {"sample", Part::kSample},         {"update", Part::kUpdate},
      {"broadcast", Part::kBroadcast}, {"checkpoint", Part::kCheckpoint}, {"report", Part::kReport}};
  for (const auto& [name, part] : parts) totals.trainer_seconds.emplace_back(name, profile_.seconds(part));
  totals.validation = validation_log_->Latest();
  const MetricsLine line = MakeMetricsLine(m, in, telemetry_->Actors(), totals);
  // A full disk: the line is lost, the file stays whole, training goes on (said once).
  const Status appended = metrics_log_->Append(line.record);
  if (appended.ok() != metrics_log_ok_) {
    if (appended.ok()) {
      spdlog::info("metrics.jsonl: appending again");
    } else {
      spdlog::error("{} (lines are dropped until it can)", appended.message());
    }
    metrics_log_ok_ = appended.ok();
  }
  telemetry_->OnReport(line.record, line.values);
  if (!progress_line) return;
  const double dt = Seconds(now - last_progress_);
  spdlog::info(
      "update {} ({:.1f}/s) | env steps {} ({:.0f}/s) | replay {} | policy v{} | actors {} | episodes {} | "
      "success {:.2f} | refused {}",
      totals.updates, (agent_->updates() - updates_at_progress_) / dt, totals.env_steps,
      static_cast<double>(in.steps - steps_at_progress_) / dt, totals.replay_size, totals.policy_version,
      totals.live_actors, totals.episodes, line.values.success_rate,
      line.record.Get(metrics::training::kRefused).value_or(0));
  last_progress_ = now;
  updates_at_progress_ = agent_->updates();
  steps_at_progress_ = in.steps;
}

Status Learner::Run(const std::atomic<bool>& stop) {
  started_ = last_progress_ = std::chrono::steady_clock::now();
  updates_at_progress_ = agent_->updates();  // resumed runs count from where they resumed
  CFSNAV_RETURN_IF_ERROR(Broadcast());       // actors act with the current policy after their warm-up
  ingest_thread_ = std::thread([this] {
    while (!ingest_stop_) {
      const Status s = ingest_->PollOnce(100ms, ingest_stop_);
      if (!s.ok() && s.code() != StatusCode::kCancelled) spdlog::error("ingest: {}", s.message());
    }
  });
  if (replay_store_ != nullptr) persist_thread_ = std::thread([this] { PersistLoop(); });
  last_persist_request_ = started_;
  const auto persist_period = std::chrono::duration<double>(config_.replay().persist_period_s());
  std::mt19937_64 rng(config_.seed() ^ 0x5eed);
  const int batch = config_.sac().batch_size();
  const int64_t max_updates = config_.learner().max_updates();
  sac::UpdateMetrics last;
  profile_ = {};
  while (!stop && (max_updates == 0 || agent_->updates() < max_updates)) {
    PollStatuses();
    if (std::chrono::steady_clock::now() - last_persist_request_ > persist_period) RequestPersist();
    profile_.Lap(Part::kReport);
    const Status admitted = limiter_->AwaitAndSample(batch, 200ms);
    profile_.Lap(Part::kWait);
    if (!admitted.ok()) {
      if (admitted.code() != StatusCode::kDeadlineExceeded) break;
      if (Seconds(std::chrono::steady_clock::now() - last_progress_) > 5.0) Report(last, true);
      profile_.Lap(Part::kReport);
      continue;
    }
    int restored = 0;
    auto sampled = replay_->Sample(batch, &rng, &restored);
    profile_.Lap(Part::kSample);
    if (!sampled.ok()) {
      spdlog::warn("replay: {}", sampled.status().message());
      continue;
    }
    sampled_ += batch;
    sampled_restored_ += restored;
    const auto update_started = std::chrono::steady_clock::now();
    const sac::UpdateMetrics m = agent_->Update(*sampled);
    telemetry_->OnUpdate(Seconds(std::chrono::steady_clock::now() - update_started));
    profile_.Lap(Part::kUpdate);
    // Actor and temperature figures come from the latest update that had an actor step.
    const sac::UpdateMetrics previous = last;
    last = m;
    if (!m.actor_updated) {
      last.actor_loss = previous.actor_loss;
      last.alpha_loss = previous.alpha_loss;
      last.entropy = previous.entropy;
    }
    const int64_t u = agent_->updates();
    if (u % config_.learner().broadcast_every_updates() == 0) CFSNAV_RETURN_IF_ERROR(Broadcast());
    profile_.Lap(Part::kBroadcast);
    if (u % config_.checkpoint().every_updates() == 0) CFSNAV_RETURN_IF_ERROR(Checkpoint());
    profile_.Lap(Part::kCheckpoint);
    const bool progress = Seconds(std::chrono::steady_clock::now() - last_progress_) > 5.0;
    if (u % config_.learner().metrics_every_updates() == 0 || progress) Report(last, progress);
    if (mask_log_ && u % config_.learner().mask_every_updates() == 0) LogMasks(last);
    profile_.Lap(Part::kReport);
  }
  ingest_stop_ = true;
  limiter_->Close();
  ingest_thread_.join();
  CFSNAV_RETURN_IF_ERROR(Broadcast());
  CFSNAV_RETURN_IF_ERROR(Checkpoint());  // and the last persist, which the persister finishes before it stops
  {
    MutexLock lock(&persist_mu_);
    persist_stop_ = true;
    persist_cv_.NotifyAll();
  }
  if (persist_thread_.joinable()) persist_thread_.join();
  spdlog::info("learner done at update {} (policy version {})", agent_->updates(), policy_version_);
  return Status::Ok();
}

}  // namespace cfsnav::learner
