#include "learner/metrics_line.h"

#include <array>

#include "common/dds/wire.h"
#include "common/metrics/episode_outcome.h"
#include "common/metrics/training_keys.h"

namespace cfsnav::learner {

namespace key = metrics::training;

MetricsLine MakeMetricsLine(const sac::UpdateMetrics& m, const ingest::IngestCounters& in,
                            const std::map<uint32_t, dds::ActorStatusMsg>& actors, const TrainerTotals& t) {
  // What the actors' recent episodes did, and how they ended: the mean over actors.
  double success = 0, spl = 0, episode_return = 0;
  std::array<double, metrics::kEndingCount> endings{};
  for (const auto& [id, s] : actors) {
    const double share = 1.0 / static_cast<double>(actors.size());
    for (int k = 0; k < metrics::kEndingCount; ++k) endings[k] += share * s.ending_rate[k];
    success += s.success_rate / static_cast<double>(actors.size());
    spl += s.spl / static_cast<double>(actors.size());
    episode_return += s.episode_return / static_cast<double>(actors.size());
  }
  uint64_t refused = 0;
  for (uint64_t r : in.refused) refused += r;
  metrics::MetricsRecord record;
  record.Set(key::kUpdate, static_cast<double>(t.updates));
  record.Set(key::kWallTime, t.wall_time);
  record.Set(key::kEnvSteps, static_cast<double>(t.env_steps));
  record.Set(key::kCriticLoss, m.critic_loss);
  record.Set(key::kActorLoss, m.actor_loss);
  record.Set(key::kAlpha, m.alpha);
  record.Set(key::kEntropy, m.entropy);
  record.Set(key::kReconstructionLoss, m.reconstruction_loss);
  record.Set(key::kQMean, m.q_mean);
  record.Set(key::kTargetQMean, m.target_q_mean);
  record.Set(key::kCriticGradNorm, m.critic_grad_norm);
  record.Set(key::kLrScale, m.lr_scale);
  record.Set(key::kPolicyVersion, static_cast<double>(t.policy_version));
  record.Set(key::kReplaySize, static_cast<double>(t.replay_size));
  record.Set(key::kReplayCapacity, static_cast<double>(t.replay_capacity));
  record.Set(key::kReplayRestored, static_cast<double>(t.replay_restored));
  // The run's env_steps when the restored replay was written: what came after it was lost.
  if (t.replay_restored > 0)
    record.Set(key::kReplayRestoredAtEnvSteps, static_cast<double>(t.replay_restored_at_env_steps));
  record.Set(key::kSampledRestoredFraction, t.sampled_restored_fraction);
  if (t.persisted) {
    record.Set(key::kReplayPersisted, static_cast<double>(t.persisted->transitions_on_disk));
    record.Set(key::kReplayDiskMb, static_cast<double>(t.persisted->disk_bytes) / 1e6);
    record.Set(key::kReplayPersistSeconds, t.persisted->seconds);
    record.Set(key::kReplayPersistLockMs, t.persisted->longest_lock_ms);
  }
  record.Set(key::kRefused, static_cast<double>(refused));
  record.Set(key::kOrphanSteps, static_cast<double>(in.orphan_steps));
  record.Set(key::kSeqGaps, static_cast<double>(in.seq_gaps));
  record.Set(key::kActors, static_cast<double>(t.live_actors));
  record.Set(key::kEpisodes, static_cast<double>(t.episodes));
  record.Set(key::kSuccessRate, success);
  record.Set(key::kSpl, spl);
  record.Set(key::kEpisodeReturn, episode_return);
  for (int k = 0; k < metrics::kEndingCount; ++k) record.Set(metrics::EndingRateKey(metrics::kEndings[k]), endings[k]);
  // Refusals per reason; per actor what it sent and what it reports.
  for (int r = 1; r < dds::kRejectionKinds; ++r) {
    record.Set(key::RefusedKey(dds::RejectionName(static_cast<dds::Rejection>(r))), static_cast<double>(in.refused[r]));
  }
  for (const auto& [id, steps] : in.steps_by_actor)
    record.SetActor(id, key::kActorIngestedSteps, static_cast<double>(steps));
  for (const auto& [id, s] : actors) {
    if (!in.steps_by_actor.contains(id)) record.SetActor(id, key::kActorIngestedSteps, 0);
    record.SetActor(id, key::kActorEnvSteps, static_cast<double>(s.env_steps));
    record.SetActor(id, key::kActorPolicyVersion, static_cast<double>(s.policy_version));
    record.SetActor(id, key::kActorPolicyLatencyMs, s.policy_latency_ms);
    record.SetActor(id, key::kActorStepsPerSecond, s.steps_per_second);
    const std::pair<const char*, double> seconds[] = {
        {"policy", s.seconds.policy}, {"physics", s.seconds.physics},     {"camera", s.seconds.camera},
        {"reward", s.seconds.reward}, {"transport", s.seconds.transport}, {"held_back", s.seconds.held_back},
        {"other", s.seconds.other}};
    for (const auto& [part, value] : seconds) record.SetActor(id, key::ActorSecondsKey(part), value);
  }
  for (const auto& [part, seconds] : t.trainer_seconds) record.Set(key::TrainerSecondsKey(part), seconds);
  // Each CFS mask's learning dynamics (issue 18): the zero fraction (the paper's figure), the
  // gate values' quantiles, the share of channels with a gradient, channels opened and closed
  // since the start.
  for (const policy::CfsMaskStats& s : m.cfs_masks) {
    record.Set(key::MaskKey(key::MaskStat::kZeroFraction, s.name), s.zero_fraction);
    record.Set(key::MaskKey(key::MaskStat::kGateP10, s.name), s.gate_p10);
    record.Set(key::MaskKey(key::MaskStat::kGateP50, s.name), s.gate_p50);
    record.Set(key::MaskKey(key::MaskStat::kGateP90, s.name), s.gate_p90);
    record.Set(key::MaskKey(key::MaskStat::kGradFraction, s.name), s.grad_fraction);
    record.Set(key::MaskKey(key::MaskStat::kOpened, s.name), s.opened);
    record.Set(key::MaskKey(key::MaskStat::kClosed, s.name), s.closed);
  }
  if (!m.cfs_masks.empty()) record.Set(key::kCfsEps, m.cfs_eps);
  // The actor's Gaussian (its latest update): log-std, tanh saturation and the mean action.
  if (!m.actor.mean_action.empty()) {
    record.Set(key::kActorLogStd, m.actor.log_std_mean);
    record.Set(key::kActorSaturated, m.actor.saturated_fraction);
    const char* actions[] = {"forward", "climb", "yaw"};
    for (std::size_t a = 0; a < m.actor.mean_action.size() && a < 3; ++a) {
      record.Set(key::ActorMeanKey(actions[a]), m.actor.mean_action[a]);
    }
  }
  // The launcher's newest validation of a checkpoint (eval.jsonl), on every line once there is one.
  if (t.validation) {
    record.Set(key::kValidationUpdate, static_cast<double>(t.validation->update));
    record.Set(key::kValidationSuccessRate, t.validation->success_rate);
    record.Set(key::kValidationSpl, t.validation->spl);
    record.Set(key::kBestUpdate, static_cast<double>(t.validation->best_update));
    record.Set(key::kBestSuccessRate, t.validation->best_success_rate);
  }
  ReportValues values{
      t.updates, t.env_steps, t.policy_version, t.replay_size, m.critic_loss, m.actor_loss,   m.reconstruction_loss,
      m.alpha,   m.entropy,   m.q_mean,         success,       spl,           episode_return, {},
      in};
  for (const policy::CfsMaskStats& s : m.cfs_masks) values.cfs_zero_fraction.emplace_back(s.name, s.zero_fraction);
  return {std::move(record), std::move(values)};
}

}  // namespace cfsnav::learner
