#include "learner/telemetry.h"

#include <algorithm>
#include <limits>
#include <tuple>

#include <nlohmann/json.hpp>

#include "common/dds/wire.h"

namespace cfsnav::learner {
namespace {

using Json = nlohmann::ordered_json;

double Seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

metrics::Labels Actor(uint32_t id) { return {{"actor", std::to_string(id)}}; }

// Counts are at most dds::kMaxStatusCount each, but a sender alternating a huge count with a
// "restart" adds one every second status: the total saturates rather than overflows.
int64_t SaturatingAdd(int64_t total, uint64_t episodes) {
  return static_cast<int64_t>(
      std::min<uint64_t>(static_cast<uint64_t>(total) + episodes, std::numeric_limits<int64_t>::max()));
}

// The per-actor gauges (RefreshActorGauges), removed with a forgotten actor.
constexpr const char* kActorGauges[] = {"cfsnav_actor_live", "cfsnav_actor_last_seen_seconds",
                                        "cfsnav_actor_steps_per_second", "cfsnav_actor_policy_version",
                                        "cfsnav_actor_policy_latency_seconds"};

}  // namespace

Telemetry::Telemetry(const TelemetryOptions& options) : options_(options) {
  update_seconds_ = registry_.GetHistogram("cfsnav_update_seconds", "Duration of one SAC+RAE(+CFS) update.",
                                           {0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5});
  registry_.GetGauge("cfsnav_replay_capacity", "Replay capacity, in transitions.")
      ->Set(static_cast<double>(options.replay_capacity));
}

Status Telemetry::OnActorStatus(const dds::ActorStatusMsg& status) {
  if (Status ok = dds::CheckActorStatus(status); !ok.ok()) {
    registry_.GetCounter("cfsnav_actor_status_refused_total", "Actor statuses refused (dds::CheckActorStatus).")->Inc();
    return ok;
  }
  const auto now = std::chrono::steady_clock::now();
  MutexLock lock(&mu_);
  const auto it = actors_.find(status.actor_id);
  if (it != actors_.end()) {
    const uint64_t before = it->second.status.episodes;
    episodes_total_ =
        SaturatingAdd(episodes_total_, status.episodes >= before ? status.episodes - before : status.episodes);
  } else if (!resumed_ && now - started_ < options_.forget_after) {
    // An actor's first status in a fresh run counts what it did before this learner heard it;
    // one that comes back after being forgotten only sets where its count starts.
    episodes_total_ = SaturatingAdd(episodes_total_, status.episodes);
  }
  actors_[status.actor_id] = {status, now};
  Forget(now);
  return Status::Ok();
}

void Telemetry::Forget(std::chrono::steady_clock::time_point now) {
  std::vector<uint32_t> gone;
  for (const auto& [id, seen] : actors_) {
    if (now - seen.at > options_.forget_after) gone.push_back(id);
  }
  while (actors_.size() - gone.size() > options_.max_actors) {
    auto oldest = actors_.end();
    for (auto it = actors_.begin(); it != actors_.end(); ++it) {
      if (std::find(gone.begin(), gone.end(), it->first) != gone.end()) continue;
      if (oldest == actors_.end() || it->second.at < oldest->second.at) oldest = it;
    }
    gone.push_back(oldest->first);
  }
  for (const uint32_t id : gone) {
    actors_.erase(id);
    for (const char* name : kActorGauges) registry_.Remove(name, Actor(id));
  }
}

void Telemetry::ResumeEpisodes(int64_t before) {
  MutexLock lock(&mu_);
  episodes_total_ = before;
  resumed_ = true;
}

int64_t Telemetry::EpisodesTotal() const {
  MutexLock lock(&mu_);
  return episodes_total_;
}

void Telemetry::OnUpdate(double seconds) { update_seconds_->Observe(seconds); }

void Telemetry::OnReport(const metrics::MetricsRecord& record, const ReportValues& v) {
  std::string line = record.ToJson();
  {
    MutexLock lock(&mu_);
    Keep(&history_, kHistory, v.update, std::move(line));
    previous_ = latest_;
    latest_ = {Seconds(std::chrono::steady_clock::now() - started_), static_cast<double>(v.update),
               static_cast<double>(v.env_steps)};
  }
  metrics::Registry& r = registry_;
  r.GetCounter("cfsnav_updates_total", "Learner updates done (a resumed run continues its count).")
      ->SetTotal(static_cast<uint64_t>(v.update));
  r.GetCounter("cfsnav_env_steps_total", "UAV steps accepted into replay over the run.")->SetTotal(v.env_steps);
  r.GetCounter("cfsnav_ingest_batches_total", "Transition batches accepted since the learner started.")
      ->SetTotal(v.ingest.batches);
  for (int k = 1; k < dds::kRejectionKinds; ++k) {
    r.GetCounter("cfsnav_ingest_refused_total", "Transition batches refused, by reason.",
                 {{"reason", dds::RejectionName(static_cast<dds::Rejection>(k))}})
        ->SetTotal(v.ingest.refused[k]);
  }
  r.GetCounter("cfsnav_ingest_orphan_steps_total", "Steps of episodes whose start this learner never saw.")
      ->SetTotal(v.ingest.orphan_steps);
  r.GetCounter("cfsnav_ingest_seq_gaps_total", "Batches missing between an actor's consecutive ones.")
      ->SetTotal(v.ingest.seq_gaps);
  r.GetGauge("cfsnav_replay_size", "Transitions in replay.")->Set(static_cast<double>(v.replay_size));
  // The replay on disk, as the newest persist committed it (absent before the first), and the
  // newest validation of a checkpoint (absent before the first).
  const std::tuple<const char*, const char*, const char*, double> when_present[] = {
      {"replay_persisted", "cfsnav_replay_persisted", "Transitions the newest replay commit on disk holds.", 1},
      {"replay_disk_mb", "cfsnav_replay_disk_bytes", "Bytes the replay files take.", 1e6},
      {"replay_persist_seconds", "cfsnav_replay_persist_seconds", "Seconds the newest replay persist took.", 1},
      {"replay_persist_lock_ms", "cfsnav_replay_persist_lock_seconds",
       "Longest hold of the replay lock in the newest persist, seconds.", 1e-3},
      {"validation_update", "cfsnav_validation_update", "Update count of the newest validated checkpoint.", 1},
      {"validation_success_rate", "cfsnav_validation_success_rate",
       "Success rate of the newest validation (deterministic policy, validation episodes).", 1},
      {"validation_spl", "cfsnav_validation_spl", "SPL of the newest validation.", 1},
      {"best_update", "cfsnav_best_checkpoint_update", "Update count of the checkpoint kept as best.pb.", 1},
      {"best_success_rate", "cfsnav_best_validation_success_rate", "Validation success rate of best.pb.", 1}};
  for (const auto& [field, name, help, scale] : when_present) {
    if (const auto value = record.Get(field)) r.GetGauge(name, help)->Set(*value * scale);
  }
  r.GetGauge("cfsnav_policy_version", "Newest policy version broadcast.")->Set(static_cast<double>(v.policy_version));
  const std::pair<const char*, double> losses[] = {
      {"critic", v.critic_loss}, {"actor", v.actor_loss}, {"reconstruction", v.reconstruction_loss}};
  for (const auto& [name, value] : losses) {
    r.GetGauge("cfsnav_loss", "Latest loss, by network.", {{"loss", name}})->Set(value);
  }
  r.GetGauge("cfsnav_temperature", "SAC temperature alpha.")->Set(v.alpha);
  r.GetGauge("cfsnav_policy_entropy", "Policy entropy estimate of the latest actor update.")->Set(v.entropy);
  r.GetGauge("cfsnav_q_mean", "Mean Q of the latest critic update.")->Set(v.q_mean);
  r.GetGauge("cfsnav_success_rate", "Success rate of the actors' recent episodes (mean over actors).")
      ->Set(v.success_rate);
  r.GetGauge("cfsnav_spl", "SPL of the actors' recent episodes (mean over actors).")->Set(v.spl);
  r.GetGauge("cfsnav_episode_return", "Return of the actors' recent episodes (mean over actors).")
      ->Set(v.episode_return);
  for (const auto& [layer, fraction] : v.cfs_zero_fraction) {
    r.GetGauge("cfsnav_cfs_zero_fraction", "Fraction of a CFS mask's features switched off.", {{"layer", layer}})
        ->Set(fraction);
  }
}

std::map<uint32_t, dds::ActorStatusMsg> Telemetry::Actors() const {
  MutexLock lock(&mu_);
  std::map<uint32_t, dds::ActorStatusMsg> out;
  for (const auto& [id, seen] : actors_) out[id] = seen.status;
  return out;
}

bool Telemetry::Live(const Seen& seen, std::chrono::steady_clock::time_point now) const {
  return now - seen.at <= options_.actor_timeout;
}

int Telemetry::LiveActors() const {
  const auto now = std::chrono::steady_clock::now();
  MutexLock lock(&mu_);
  int live = 0;
  for (const auto& [id, seen] : actors_) live += Live(seen, now) ? 1 : 0;
  return live;
}

void Telemetry::RefreshActorGauges() {
  const auto now = std::chrono::steady_clock::now();
  MutexLock lock(&mu_);
  Forget(now);
  int live = 0;
  for (const auto& [id, seen] : actors_) {
    const double ago = Seconds(now - seen.at);
    const bool is_live = Live(seen, now);
    live += is_live ? 1 : 0;
    registry_.GetGauge("cfsnav_actor_live", "1 while the actor's status keeps arriving.", Actor(id))
        ->Set(is_live ? 1 : 0);
    registry_.GetGauge("cfsnav_actor_last_seen_seconds", "Seconds since the actor's last status.", Actor(id))->Set(ago);
    registry_.GetGauge("cfsnav_actor_steps_per_second", "The actor's UAV steps per second.", Actor(id))
        ->Set(seen.status.steps_per_second);
    registry_.GetGauge("cfsnav_actor_policy_version", "Policy version the actor acts with.", Actor(id))
        ->Set(static_cast<double>(seen.status.policy_version));
    registry_.GetGauge("cfsnav_actor_policy_latency_seconds", "Publish-to-applied latency of its policy.", Actor(id))
        ->Set(seen.status.policy_latency_ms / 1000);
  }
  registry_.GetGauge("cfsnav_actors_live", "Actors whose status keeps arriving.")->Set(live);
}

std::string Telemetry::StatusJson() const {
  const auto now = std::chrono::steady_clock::now();
  MutexLock lock(&mu_);
  Json out = Json::object();
  // The newest metrics line as the record wrote it (valid JSON: non-finite values are null).
  Json status = history_.empty() ? Json(nullptr) : Json::parse(history_.back().second, nullptr, false);
  out["status"] = status.is_discarded() ? Json(nullptr) : std::move(status);
  const double dt = latest_.seconds - previous_.seconds;
  // nlohmann writes a non-finite number (a rate, anything a status held) as null, never "nan".
  out["updates_per_s"] = dt > 0 ? (latest_.update - previous_.update) / dt : 0.0;
  out["env_steps_per_s"] = dt > 0 ? (latest_.env_steps - previous_.env_steps) / dt : 0.0;
  out["actor_timeout_s"] = static_cast<double>(options_.actor_timeout.count()) / 1000;
  out["learner_incarnation"] = dds::IncarnationName(options_.learner_incarnation);
  Json actors = Json::array();
  for (const auto& [id, seen] : actors_) {
    const dds::ActorStatusMsg& s = seen.status;
    actors.push_back({{"id", id},
                      {"host", s.host},
                      {"state", Live(seen, now) ? "live" : "lost"},
                      {"last_seen_s", Seconds(now - seen.at)},
                      {"env_steps", s.env_steps},
                      {"episodes", s.episodes},
                      {"steps_per_second", s.steps_per_second},
                      {"policy_version", s.policy_version},
                      {"policy_latency_ms", s.policy_latency_ms},
                      {"success_rate", s.success_rate},
                      {"spl", s.spl},
                      {"episode_return", s.episode_return},
                      {"policy_incarnation", dds::IncarnationName(s.policy_incarnation)},
                      {"policy_of_this_learner", s.policy_incarnation == options_.learner_incarnation}});
  }
  out["actors"] = std::move(actors);
  // A host name is printable ASCII (CheckActorStatus); nothing here can be invalid UTF-8.
  return out.dump(-1, ' ', false, Json::error_handler_t::replace);
}

void Telemetry::Keep(Lines* lines, std::size_t most, int64_t update, std::string line) {
  lines->emplace_back(update, std::move(line));
  while (lines->size() > most) lines->pop_front();
}

std::string Telemetry::LinesAfter(const Lines& lines, int64_t since) {
  std::string out = "[";
  bool first = true;
  for (const auto& [update, line] : lines) {
    if (update <= since) continue;
    if (!first) out += ",";
    out += line;
    first = false;
  }
  return out + "]";
}

void Telemetry::OnMasks(int64_t update, const metrics::MetricsRecord& record) {
  std::string line = record.ToJson();
  MutexLock lock(&mu_);
  Keep(&mask_history_, kMaskHistory, update, std::move(line));
}

std::string Telemetry::HistoryJson(int64_t since) const {
  MutexLock lock(&mu_);
  return LinesAfter(history_, since);
}

std::string Telemetry::MaskHistoryJson(int64_t since) const {
  MutexLock lock(&mu_);
  return LinesAfter(mask_history_, since);
}

}  // namespace cfsnav::learner
