#include "learner/learner.h"

#include <cstdio>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "common/dds/wire.h"
#include "common/metrics/metrics_record.h"
#include "common/policy/policy_spec.h"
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
}

Expected<std::unique_ptr<Learner>> Learner::Create(const config::Config& c, const std::string& config_text) {
  std::unique_ptr<Learner> l(new Learner(c));
  l->config_text_ = config_text;
  const obs::ObservationSpec observation = obs::ObservationSpec::FromConfig(c.camera());
  const replay::ReplayOptions replay_options{.capacity = c.replay().capacity(), .observation = observation};
  // A clear error now rather than an OOM kill hours in, when replay fills.
  const int64_t need = replay::ReplayBuffer::BytesAtCapacity(replay_options), available = AvailableMemoryBytes();
  if (available > 0 && need > available) {
    const auto gib = [](int64_t b) { return std::to_string(static_cast<double>(b) / (1 << 30)).substr(0, 5) + " GiB"; };
    return InvalidArgument("replay.capacity = " + std::to_string(c.replay().capacity()) + ": replay needs " +
                           gib(need) + " at capacity (" + std::to_string(observation.width) + "x" +
                           std::to_string(observation.height) + " frames of " + std::to_string(observation.depth_bits) +
                           " bits), only " + gib(available) +
                           " of memory is available; lower replay.capacity or the image size");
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
                                     static_cast<uint32_t>(c.env().num_uavs() * c.actor().steps_per_batch())};
  l->ingest_ = std::make_unique<ingest::Ingest>(l->transitions_.get(), l->replay_.get(), l->limiter_.get(), expect);
  l->checkpoints_ = std::make_unique<checkpoint::CheckpointStore>(c.learner().run_dir(), c.checkpoint().keep_last());
  CFSNAV_RETURN_IF_ERROR(l->Resume());
  // An actor is lost after three missed statuses (at least 5 s: a held-back write delays one).
  const auto timeout =
      std::chrono::milliseconds(static_cast<int64_t>(std::max(5.0, 3.0 * c.actor().status_period_s()) * 1000));
  l->telemetry_ = std::make_unique<Telemetry>(timeout, c.replay().capacity());
  if (c.dashboard().enabled()) {
    Telemetry* t = l->telemetry_.get();
    l->dashboard_ = std::make_unique<http::DashboardServer>(
        http::DashboardSources{&t->registry(), [t] { t->RefreshActorGauges(); }, [t] { return t->StatusJson(); },
                               [t](int64_t since) { return t->HistoryJson(since); }});
    CFSNAV_RETURN_IF_ERROR(l->dashboard_->Start(c.dashboard()));
    spdlog::info("dashboard at http://{}:{}/ (metrics at /metrics)", c.dashboard().bind_address(),
                 l->dashboard_->port());
  }
  const std::string metrics = (fs::path(c.learner().run_dir()) / "metrics.jsonl").string();
  l->metrics_log_.open(metrics, std::ios::app);
  if (!l->metrics_log_) return InvalidArgument("learner.run_dir: cannot append to " + metrics);
  return l;
}

Status Learner::Resume() {
  auto payload = checkpoints_->LoadNewestValid();
  if (!payload.ok()) {
    if (payload.status().code() != StatusCode::kNotFound) return payload.status();
    spdlog::info("no checkpoint in {}: starting fresh", checkpoints_->directory());
    return Status::Ok();
  }
  CFSNAV_RETURN_IF_ERROR(agent_->LoadState(*payload).WithContext("resuming from " + checkpoints_->directory()));
  policy_version_ = static_cast<uint64_t>(payload->policy_version());
  env_steps_before_resume_ = static_cast<uint64_t>(payload->env_steps());
  wall_time_before_resume_ = payload->wall_time_s();
  spdlog::info("resumed from checkpoint at update {} (policy version {}, env steps {}); replay starts empty",
               agent_->updates(), policy_version_, env_steps_before_resume_);
  return Status::Ok();
}

Status Learner::Broadcast() {
  nn::FlattenValues(agent_->PolicyParameters(), &flat_);
  ++policy_version_;
  return policy_out_->Write(dds::PackPolicy(policy_version_, static_cast<uint64_t>(agent_->updates()),
                                            nn::Fingerprint(agent_->PolicyParameters()), flat_));
}

Status Learner::Checkpoint() {
  checkpoint::Payload p;
  agent_->SaveState(&p);
  p.set_policy_version(static_cast<int64_t>(policy_version_));
  p.set_env_steps(static_cast<int64_t>(env_steps_before_resume_ + ingest_->counters().steps));
  p.set_wall_time_s(wall_time_before_resume_ + Seconds(std::chrono::steady_clock::now() - started_));
  p.set_config_text(config_text_);
  const Status s = checkpoints_->Write(p);
  // A full disk: the previous checkpoints are intact and training goes on.
  if (!s.ok()) spdlog::error("checkpoint at update {} failed: {}", agent_->updates(), s.message());
  return Status::Ok();
}

void Learner::PollStatuses() {
  (void)statuses_->Take(0ms, 64, [&](const dds::ActorStatusMsg& s) { telemetry_->OnActorStatus(s); });
}

void Learner::Report(const sac::UpdateMetrics& m, bool progress_line) {
  const auto now = std::chrono::steady_clock::now();
  const ingest::IngestCounters in = ingest_->counters();
  const std::map<uint32_t, dds::ActorStatusMsg> actors = telemetry_->Actors();
  double success = 0, episode_return = 0, spl = 0;
  // How the actors' recent episodes ended, mean over actors.
  std::vector<std::pair<const char*, double>> endings = {{"uav_collision_rate", 0},     {"obstacle_collision_rate", 0},
                                                         {"scenery_collision_rate", 0}, {"ground_contact_rate", 0},
                                                         {"left_volume_rate", 0},       {"timeout_rate", 0}};
  uint64_t episodes = 0;
  for (const auto& [id, s] : actors) {
    const double share = 1.0 / static_cast<double>(actors.size());
    const double rates[] = {s.uav_collision_rate,  s.obstacle_collision_rate, s.scenery_collision_rate,
                            s.ground_contact_rate, s.left_volume_rate,        s.timeout_rate};
    for (std::size_t k = 0; k < endings.size(); ++k) endings[k].second += share * rates[k];
    success += s.success_rate / static_cast<double>(actors.size());
    spl += s.spl / static_cast<double>(actors.size());
    episode_return += s.episode_return / static_cast<double>(actors.size());
    episodes += s.episodes;
  }
  uint64_t refused = 0;
  for (uint64_t r : in.refused) refused += r;
  metrics::MetricsRecord record;
  record.Set("update", static_cast<double>(m.update + 1));
  record.Set("wall_time", wall_time_before_resume_ + Seconds(now - started_));
  record.Set("env_steps", static_cast<double>(env_steps_before_resume_ + in.steps));
  record.Set("critic_loss", m.critic_loss);
  record.Set("actor_loss", m.actor_loss);
  record.Set("alpha", m.alpha);
  record.Set("entropy", m.entropy);
  record.Set("reconstruction_loss", m.reconstruction_loss);
  record.Set("q_mean", m.q_mean);
  record.Set("lr_scale", m.lr_scale);
  record.Set("policy_version", static_cast<double>(policy_version_));
  record.Set("replay_size", static_cast<double>(replay_->size()));
  record.Set("replay_capacity", static_cast<double>(config_.replay().capacity()));
  record.Set("refused", static_cast<double>(refused));
  record.Set("orphan_steps", static_cast<double>(in.orphan_steps));
  record.Set("seq_gaps", static_cast<double>(in.seq_gaps));
  record.Set("actors", static_cast<double>(telemetry_->LiveActors()));
  record.Set("episodes", static_cast<double>(episodes));
  record.Set("success_rate", success);
  record.Set("spl", spl);
  record.Set("episode_return", episode_return);
  for (const auto& [name, rate] : endings) record.Set(name, rate);
  // Refusals per reason; per actor what it sent and what it reports.
  for (int r = 1; r < dds::kRejectionKinds; ++r) {
    record.Set(std::string("refused_") + dds::RejectionName(static_cast<dds::Rejection>(r)),
               static_cast<double>(in.refused[r]));
  }
  for (const auto& [id, steps] : in.steps_by_actor) record.SetActor(id, "ingested_steps", static_cast<double>(steps));
  for (const auto& [id, s] : actors) {
    if (!in.steps_by_actor.contains(id)) record.SetActor(id, "ingested_steps", 0);
    record.SetActor(id, "env_steps", static_cast<double>(s.env_steps));
    record.SetActor(id, "policy_version", static_cast<double>(s.policy_version));
    record.SetActor(id, "policy_latency_ms", s.policy_latency_ms);
    record.SetActor(id, "steps_per_second", s.steps_per_second);
  }
  for (std::size_t i = 0; i < m.cfs_zero_fraction.names.size(); ++i) {
    record.Set(std::string("cfs_zero_fraction_") + m.cfs_zero_fraction.names[i], m.cfs_zero_fraction.values[i]);
  }
  metrics_log_ << record.ToJson() << "\n";
  metrics_log_.flush();
  ReportValues values{m.update + 1,
                      env_steps_before_resume_ + in.steps,
                      policy_version_,
                      replay_->size(),
                      m.critic_loss,
                      m.actor_loss,
                      m.reconstruction_loss,
                      m.alpha,
                      m.entropy,
                      m.q_mean,
                      success,
                      spl,
                      episode_return,
                      {},
                      in};
  for (std::size_t i = 0; i < m.cfs_zero_fraction.names.size(); ++i) {
    values.cfs_zero_fraction.emplace_back(m.cfs_zero_fraction.names[i], m.cfs_zero_fraction.values[i]);
  }
  telemetry_->OnReport(record, values);
  if (!progress_line) return;
  const double dt = Seconds(now - last_progress_);
  spdlog::info(
      "update {} ({:.1f}/s) | env steps {} ({:.0f}/s) | replay {} | policy v{} | actors {} | episodes {} | "
      "success {:.2f} | refused {}",
      m.update + 1, (agent_->updates() - updates_at_progress_) / dt, env_steps_before_resume_ + in.steps,
      static_cast<double>(in.steps - steps_at_progress_) / dt, replay_->size(), policy_version_,
      telemetry_->LiveActors(), episodes, success, refused);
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
  std::mt19937_64 rng(config_.seed() ^ 0x5eed);
  const int batch = config_.sac().batch_size();
  const int64_t max_updates = config_.learner().max_updates();
  sac::UpdateMetrics last;
  while (!stop && (max_updates == 0 || agent_->updates() < max_updates)) {
    PollStatuses();
    const Status admitted = limiter_->AwaitAndSample(batch, 200ms);
    if (!admitted.ok()) {
      if (admitted.code() != StatusCode::kDeadlineExceeded) break;
      if (Seconds(std::chrono::steady_clock::now() - last_progress_) > 5.0) Report(last, true);
      continue;
    }
    auto sampled = replay_->Sample(batch, &rng);
    if (!sampled.ok()) {
      spdlog::warn("replay: {}", sampled.status().message());
      continue;
    }
    const auto update_started = std::chrono::steady_clock::now();
    const sac::UpdateMetrics m = agent_->Update(*sampled);
    telemetry_->OnUpdate(Seconds(std::chrono::steady_clock::now() - update_started));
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
    if (u % config_.checkpoint().every_updates() == 0) CFSNAV_RETURN_IF_ERROR(Checkpoint());
    const bool progress = Seconds(std::chrono::steady_clock::now() - last_progress_) > 5.0;
    if (u % config_.learner().metrics_every_updates() == 0 || progress) Report(last, progress);
  }
  ingest_stop_ = true;
  limiter_->Close();
  ingest_thread_.join();
  CFSNAV_RETURN_IF_ERROR(Broadcast());
  CFSNAV_RETURN_IF_ERROR(Checkpoint());
  spdlog::info("learner done at update {} (policy version {})", agent_->updates(), policy_version_);
  return Status::Ok();
}

}  // namespace cfsnav::learner
