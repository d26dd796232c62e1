// The deterministic policy as a flight computer runs it, outside the simulator: built from a
// learner checkpoint (common/checkpoint/checkpoint_policy.h) or from the raw file that
// cfsnav-export writes (raw_policy_file.h), it maps each UAV's depth stack in metres (as the
// camera model gives it: common/obs/camera_model.h), its goal in the body frame (m) and its
// velocity (the command's units) to the command (common/obs/action_command.h). Inference is
// cfsnav's own policy (common/policy/policy.h, the mean action), so it computes what training and
// evaluation compute; nothing here links DDS, Bullet or EGL.
// Act() is const and may run on several threads at once; SetPrecision() must not run beside it.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/checkpoint/checkpoint_policy.h"
#include "common/nn/bf16.h"
#include "common/obs/action_command.h"
#include "common/obs/camera_model.h"
#include "common/util/status.h"

namespace cfsnav::policy {
class Policy;
}

namespace cfsnav::flight {

// The observation's shape as a caller feeds it: what a policy file must match.
struct ObservationShape {
  int frames = 0, height = 0, width = 0;
  double horizontal_fov_deg = 0, min_range = 0, max_range = 0;
};

class PolicyRuntime {
 public:
  // kInvalidArgument (naming the field and its value) for a checkpoint whose config is out of
  // range (config_validate.h) or whose policy does not fit its config (fingerprint or size).
  static Expected<std::unique_ptr<PolicyRuntime>> Create(checkpoint::CheckpointPolicy checkpoint);
  // A checkpoint file, a run directory (its newest valid checkpoint) or a raw policy file
  // (raw_policy_file.h: told apart by its magic).
  static Expected<std::unique_ptr<PolicyRuntime>> Open(const std::string& path);
  ~PolicyRuntime();

  // kInvalidArgument naming the first field that differs from `expected` and both values
  // (frames, height, width exactly; field of view and ranges to 1e-4 relative).
  Status CheckShape(const ObservationShape& expected) const;
  // `uavs` UAVs, each with frames*height*width depths (m; NCHW: frame, row, column), 3 goal
  // values and 3 velocity values; writes 3 command values per UAV. kInvalidArgument for a size
  // that does not match or a non-finite input (naming the input, the UAV and the element):
  // never a NaN command.
  Status Act(int uavs, std::span<const float> depth_m, std::span<const float> goal_body,
             std::span<const float> velocity, std::span<float> command) const;
  // Inference in bf16 where this CPU computes it natively (nn/bf16.h); the choice, with any fallback.
  nn::PrecisionChoice SetPrecision(nn::Precision asked);

  const checkpoint::CheckpointPolicy& source() const { return source_; }
  ObservationShape shape() const;
  const obs::CameraModel& camera() const { return camera_; }
  const obs::UavLimits& limits() const { return limits_; }
  int depth_size() const;  // frames * height * width, per UAV
  policy::Policy& policy() { return *policy_; }
  const policy::Policy& policy() const { return *policy_; }

 private:
  PolicyRuntime() = default;
  checkpoint::CheckpointPolicy source_;
  std::unique_ptr<policy::Policy> policy_;
  obs::CameraModel camera_;
  obs::UavLimits limits_;
  int frames_ = 0;
};

}  // namespace cfsnav::flight
