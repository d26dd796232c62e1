#include "flight/policy_runtime.h"

#include <cmath>
#include <fstream>

#include "common/config/config_validate.h"
#include "common/obs/observation_spec.h"
#include "common/policy/policy.h"
#include "common/policy/policy_spec.h"
#include "common/util/atomic_file.h"
#include "flight/raw_policy_file.h"

namespace cfsnav::flight {
namespace {

Status CheckFinite(std::span<const float> values, int per_uav, const char* input) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return InvalidArgument(std::string(input) + " of UAV " + std::to_string(i / per_uav) + ", element " +
                             std::to_string(i % per_uav) + ", is " + std::to_string(values[i]) +
                             ": inputs must be finite");
    }
  }
  return Status::Ok();
}

bool Near(double a, double b) { return std::abs(a - b) <= 1e-4 * std::max(1.0, std::abs(b)); }

}  // namespace

PolicyRuntime::~PolicyRuntime() = default;

Expected<std::unique_ptr<PolicyRuntime>> PolicyRuntime::Create(checkpoint::CheckpointPolicy checkpoint) {
  // A file's config sizes the networks: out of range, it would allocate without bound.
  const Status valid = Validate(checkpoint.config);
  if (!valid.ok()) return InvalidArgument(checkpoint.source + ": its config is out of range: " + valid.message());
  std::unique_ptr<PolicyRuntime> r(new PolicyRuntime());
  r->policy_ = std::make_unique<policy::Policy>(policy::PolicySpecFromConfig(checkpoint.config));
  const Status loaded = r->policy_->LoadFlat(checkpoint.policy, checkpoint.fingerprint, checkpoint.updates);
  if (!loaded.ok())
    return InvalidArgument(checkpoint.source + ": the policy does not fit its config: " + loaded.message());
  r->camera_ = obs::CameraModel::FromConfig(checkpoint.config.camera());
  r->limits_ = obs::UavLimits::FromConfig(checkpoint.config.uav());
  r->frames_ = obs::ObservationSpec::FromConfig(checkpoint.config.camera()).frames;
  r->source_ = std::move(checkpoint);
  return r;
}

Expected<std::unique_ptr<PolicyRuntime>> PolicyRuntime::Open(const std::string& path) {
  // The magic alone tells a raw file: a checkpoint (tens of MB with the learner's state) is read
  // once, by the checkpoint's loader.
  char magic[16] = {};
  std::ifstream(path, std::ios::binary).read(magic, sizeof(magic));
  if (IsRawPolicyFile(std::string_view(magic, sizeof(magic)))) {
    CFSNAV_ASSIGN_OR_RETURN(const std::string bytes, ReadWholeFile(path));
    CFSNAV_ASSIGN_OR_RETURN(checkpoint::CheckpointPolicy raw, ParseRawPolicy(bytes, path));
    return Create(std::move(raw));
  }
  CFSNAV_ASSIGN_OR_RETURN(checkpoint::CheckpointPolicy loaded, checkpoint::LoadCheckpointPolicy(path));
  return Create(std::move(loaded));
}

ObservationShape PolicyRuntime::shape() const {
  return {frames_,           camera_.height,   camera_.width, camera_.horizontal_fov * 180.0 / M_PI,
          camera_.min_range, camera_.max_range};
}

int PolicyRuntime::depth_size() const { return frames_ * camera_.height * camera_.width; }

Status PolicyRuntime::CheckShape(const ObservationShape& e) const {
  const ObservationShape mine = shape();
  const std::string from = " of the policy (" + source_.source + ")";
  const auto differs = [&](const char* field, double want, double have) {
    return InvalidArgument(std::string(field) + " is " + std::to_string(want) + " for the caller but " +
                           std::to_string(have) + from);
  };
  if (e.frames != mine.frames) return differs("frames", e.frames, mine.frames);
  if (e.height != mine.height) return differs("height", e.height, mine.height);
  if (e.width != mine.width) return differs("width", e.width, mine.width);
  if (!Near(e.horizontal_fov_deg, mine.horizontal_fov_deg)) {
    return differs("horizontal_fov_deg", e.horizontal_fov_deg, mine.horizontal_fov_deg);
  }
  if (!Near(e.min_range, mine.min_range)) return differs("min_range", e.min_range, mine.min_range);
  if (!Near(e.max_range, mine.max_range)) return differs("max_range", e.max_range, mine.max_range);
  return Status::Ok();
}

Status PolicyRuntime::Act(int uavs, std::span<const float> depth_m, std::span<const float> goal_body,
                          std::span<const float> velocity, std::span<float> command) const {
  if (uavs < 1) return InvalidArgument("uavs is " + std::to_string(uavs) + ": at least 1");
  const std::size_t n = static_cast<std::size_t>(uavs);
  const auto size_is = [&](const char* input, std::size_t have, std::size_t per_uav) -> Status {
    if (have == n * per_uav) return Status::Ok();
    return InvalidArgument(std::string(input) + " holds " + std::to_string(have) + " values; " + std::to_string(uavs) +
                           " UAVs need " + std::to_string(n * per_uav));
  };
  const int per_uav = depth_size();
  CFSNAV_RETURN_IF_ERROR(size_is("depth", depth_m.size(), static_cast<std::size_t>(per_uav)));
  CFSNAV_RETURN_IF_ERROR(size_is("goal", goal_body.size(), 3));
  CFSNAV_RETURN_IF_ERROR(size_is("velocity", velocity.size(), 3));
  CFSNAV_RETURN_IF_ERROR(size_is("command", command.size(), obs::kActionDim));
  CFSNAV_RETURN_IF_ERROR(CheckFinite(depth_m, per_uav, "depth"));
  CFSNAV_RETURN_IF_ERROR(CheckFinite(goal_body, 3, "goal"));
  CFSNAV_RETURN_IF_ERROR(CheckFinite(velocity, 3, "velocity"));

  std::vector<float> frames(depth_m.size());
  for (std::size_t i = 0; i < frames.size(); ++i) frames[i] = camera_.Normalise(depth_m[i]);
  std::vector<float> vector_obs(n * obs::kVectorObsDim);
  for (std::size_t u = 0; u < n; ++u) {
    for (int k = 0; k < 3; ++k) {
      vector_obs[u * obs::kVectorObsDim + k] = goal_body[u * 3 + k];
      vector_obs[u * obs::kVectorObsDim + 3 + k] = velocity[u * 3 + k];
    }
  }
  std::vector<float> actions;
  policy_->ActOnSwarm(frames, vector_obs, uavs, /*deterministic=*/true, nullptr, &actions);
  for (std::size_t u = 0; u < n; ++u) {
    const Eigen::Vector3d a(actions[u * 3], actions[u * 3 + 1], actions[u * 3 + 2]);
    const Eigen::Vector3d c = obs::CommandFromAction(limits_, a);
    for (int k = 0; k < 3; ++k) command[u * 3 + k] = static_cast<float>(c[k]);
  }
  return Status::Ok();
}

nn::PrecisionChoice PolicyRuntime::SetPrecision(nn::Precision asked) {
  // A network's precision is set when it is built: the policy is built again, with the same
  // parameters (Create checked them against this config).
  nn::PrecisionChoice choice = nn::ChoosePrecision(asked);
  policy::PolicySpec spec = policy_->spec();
  spec.precision = choice.precision;
  auto rebuilt = std::make_unique<policy::Policy>(spec);
  const Status loaded = rebuilt->LoadFlat(source_.policy, source_.fingerprint, source_.updates);
  if (!loaded.ok()) return {policy_->spec().precision, "rebuilding the policy failed: " + loaded.message()};
  policy_ = std::move(rebuilt);
  return choice;
}

}  // namespace cfsnav::flight
