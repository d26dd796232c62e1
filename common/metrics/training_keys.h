// The names of the values in the learner's metrics line (<run_dir>/metrics.jsonl; its format is
// metrics_record.h's): the one place they are spelled. learner/metrics_line.h sets them; the
// launcher's progress line, cfsnav-plot, cfsnav-study, the learner's resume and the dashboard
// read them through these names (tests/unit/learner/http checks every name the dashboard's page
// reads against LineKeys). The rates of the episodes' endings are episode_outcome.h's
// EndingRateKey. Pure; thread-safe.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace cfsnav::metrics::training {

// On every line, in the order the learner sets them.
inline constexpr std::string_view kUpdate = "update";           // updates done
inline constexpr std::string_view kWallTime = "wall_time";      // seconds, the run's (all sessions)
inline constexpr std::string_view kEnvSteps = "env_steps";      // UAV steps accepted, the run's
inline constexpr std::string_view kCriticLoss = "critic_loss";  // of the latest update, and so on
inline constexpr std::string_view kActorLoss = "actor_loss";
inline constexpr std::string_view kAlpha = "alpha";
inline constexpr std::string_view kEntropy = "entropy";
inline constexpr std::string_view kReconstructionLoss = "reconstruction_loss";
inline constexpr std::string_view kQMean = "q_mean";
inline constexpr std::string_view kTargetQMean = "target_q_mean";
inline constexpr std::string_view kCriticGradNorm = "critic_grad_norm";
inline constexpr std::string_view kLrScale = "lr_scale";
inline constexpr std::string_view kPolicyVersion = "policy_version";
inline constexpr std::string_view kReplaySize = "replay_size";
inline constexpr std::string_view kReplayCapacity = "replay_capacity";
inline constexpr std::string_view kReplayRestored = "replay_restored";
inline constexpr std::string_view kReplayRestoredAtEnvSteps = "replay_restored_at_env_steps";  // when restored
inline constexpr std::string_view kSampledRestoredFraction = "sampled_restored_fraction";
inline constexpr std::string_view kReplayPersisted = "replay_persisted";  // these four once a persist committed
inline constexpr std::string_view kReplayDiskMb = "replay_disk_mb";
inline constexpr std::string_view kReplayPersistSeconds = "replay_persist_seconds";
inline constexpr std::string_view kReplayPersistLockMs = "replay_persist_lock_ms";
inline constexpr std::string_view kRefused = "refused";
inline constexpr std::string_view kOrphanSteps = "orphan_steps";
inline constexpr std::string_view kSeqGaps = "seq_gaps";
inline constexpr std::string_view kActors = "actors";  // live
inline constexpr std::string_view kEpisodes = "episodes";
inline constexpr std::string_view kSuccessRate = "success_rate";  // the actors' recent episodes, mean over actors
inline constexpr std::string_view kSpl = "spl";
inline constexpr std::string_view kEpisodeReturn = "episode_return";
inline constexpr std::string_view kCfsEps = "cfs_eps";             // with CFS
inline constexpr std::string_view kActorLogStd = "actor_log_std";  // once the actor updated
inline constexpr std::string_view kActorSaturated = "actor_saturated";
// Once the launcher validated a checkpoint (validation_log.h): the newest validation.
inline constexpr std::string_view kValidationUpdate = "validation_update";
inline constexpr std::string_view kValidationSuccessRate = "validation_success_rate";
inline constexpr std::string_view kValidationSpl = "validation_spl";
inline constexpr std::string_view kBestUpdate = "best_update";
inline constexpr std::string_view kBestSuccessRate = "best_success_rate";

// Families: one value per member of a list the learner knows when it runs.
std::string RefusedKey(std::string_view reason);       // "refused_<reason>" (dds::RejectionName)
std::string TrainerSecondsKey(std::string_view part);  // "learner_seconds_<part>": the trainer's time profile
std::string ActorMeanKey(std::string_view action);     // "actor_mean_<action>": forward, climb, yaw
// Each CFS mask's learning dynamics: "<prefix><mask>", e.g. "cfs_zero_fraction_latent".
enum class MaskStat { kZeroFraction, kGateP10, kGateP50, kGateP90, kGradFraction, kOpened, kClosed };
std::string_view MaskStatPrefix(MaskStat stat);  // "cfs_zero_fraction_", ...
std::string MaskKey(MaskStat stat, std::string_view mask);

// Under "per_actor", per actor id: what it sent and what it reports.
inline constexpr std::string_view kActorIngestedSteps = "ingested_steps";
inline constexpr std::string_view kActorEnvSteps = "env_steps";
inline constexpr std::string_view kActorPolicyVersion = "policy_version";
inline constexpr std::string_view kActorPolicyLatencyMs = "policy_latency_ms";
inline constexpr std::string_view kActorStepsPerSecond = "steps_per_second";
std::string ActorSecondsKey(std::string_view part);  // "seconds_<part>": the actor loop's time profile

// Every name a line may hold outside "per_actor", a family as its prefix followed by '*'.
std::vector<std::string> LineKeys();
// The same for the names under "per_actor".
std::vector<std::string> ActorKeys();
// Whether `name` is one of `keys` (LineKeys' or ActorKeys'), a family's member included.
bool IsListed(std::string_view name, const std::vector<std::string>& keys);

}  // namespace cfsnav::metrics::training
