#include "common/metrics/training_keys.h"

#include "common/metrics/episode_outcome.h"

namespace cfsnav::metrics::training {
namespace {

constexpr std::string_view kRefusedPrefix = "refused_", kTrainerSecondsPrefix = "learner_seconds_",
                           kActorMeanPrefix = "actor_mean_", kActorSecondsPrefix = "seconds_";
constexpr MaskStat kMaskStats[] = {MaskStat::kZeroFraction, MaskStat::kGateP10, MaskStat::kGateP50, MaskStat::kGateP90,
                                   MaskStat::kGradFraction, MaskStat::kOpened,  MaskStat::kClosed};

std::string Joined(std::string_view prefix, std::string_view member) { return std::string(prefix).append(member); }

}  // namespace

std::string RefusedKey(std::string_view reason) { return Joined(kRefusedPrefix, reason); }
std::string TrainerSecondsKey(std::string_view part) { return Joined(kTrainerSecondsPrefix, part); }
std::string ActorMeanKey(std::string_view action) { return Joined(kActorMeanPrefix, action); }
std::string ActorSecondsKey(std::string_view part) { return Joined(kActorSecondsPrefix, part); }

std::string_view MaskStatPrefix(MaskStat stat) {
  switch (stat) {
    case MaskStat::kZeroFraction:
      return "cfs_zero_fraction_";
    case MaskStat::kGateP10:
      return "cfs_gate_p10_";
    case MaskStat::kGateP50:
      return "cfs_gate_p50_";
    case MaskStat::kGateP90:
      return "cfs_gate_p90_";
    case MaskStat::kGradFraction:
      return "cfs_grad_fraction_";
    case MaskStat::kOpened:
      return "cfs_opened_";
    case MaskStat::kClosed:
      return "cfs_closed_";
  }
  return "cfs_";
}

std::string MaskKey(MaskStat stat, std::string_view mask) { return Joined(MaskStatPrefix(stat), mask); }

std::vector<std::string> LineKeys() {
  std::vector<std::string> keys;
  for (const std::string_view k : {kUpdate,
                                   kWallTime,
                                   kEnvSteps,
                                   kCriticLoss,
                                   kActorLoss,
                                   kAlpha,
                                   kEntropy,
                                   kReconstructionLoss,
                                   kQMean,
                                   kTargetQMean,
                                   kCriticGradNorm,
                                   kLrScale,
                                   kPolicyVersion,
                                   kReplaySize,
                                   kReplayCapacity,
                                   kReplayRestored,
                                   kReplayRestoredAtEnvSteps,
                                   kSampledRestoredFraction,
                                   kReplayPersisted,
                                   kReplayDiskMb,
                                   kReplayPersistSeconds,
                                   kReplayPersistLockMs,
                                   kRefused,
                                   kOrphanSteps,
                                   kSeqGaps,
                                   kActors,
                                   kEpisodes,
                                   kSuccessRate,
                                   kSpl,
                                   kEpisodeReturn,
                                   kCfsEps,
                                   kActorLogStd,
                                   kActorSaturated,
                                   kValidationUpdate,
                                   kValidationSuccessRate,
                                   kValidationSpl,
                                   kBestUpdate,
                                   kBestSuccessRate}) {
    keys.emplace_back(k);
  }
  for (const Outcome o : kEndings) keys.push_back(EndingRateKey(o));
  for (const std::string_view prefix : {kRefusedPrefix, kTrainerSecondsPrefix, kActorMeanPrefix}) {
    keys.push_back(Joined(prefix, "*"));
  }
  for (const MaskStat s : kMaskStats) keys.push_back(MaskKey(s, "*"));
  return keys;
}

std::vector<std::string> ActorKeys() {
  std::vector<std::string> keys;
  for (const std::string_view k :
       {kActorIngestedSteps, kActorEnvSteps, kActorPolicyVersion, kActorPolicyLatencyMs, kActorStepsPerSecond}) {
    keys.emplace_back(k);
  }
  keys.push_back(ActorSecondsKey("*"));
  return keys;
}

bool IsListed(std::string_view name, const std::vector<std::string>& keys) {
  for (const std::string& k : keys) {
    const bool family = !k.empty() && k.back() == '*';
    if (family ? name.starts_with(std::string_view(k).substr(0, k.size() - 1)) : name == k) return true;
  }
  return false;
}

}  // namespace cfsnav::metrics::training
