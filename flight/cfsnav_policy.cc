// libcfsnav_policy's C API (include/cfsnav/cfsnav_policy.h) over PolicyRuntime, the observation
// recordings' reader and the PX4 frames. Errors cross the boundary as text, never as exceptions.
#include "flight/include/cfsnav/cfsnav_policy.h"

#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <span>

#include "common/obs/observation_record.h"
#include "common/util/atomic_file.h"
#include "flight/policy_runtime.h"
#include "flight/px4_frames.h"

struct cfsnav_policy {
  std::unique_ptr<cfsnav::flight::PolicyRuntime> runtime;
};

struct cfsnav_recording {
  cfsnav::obs::Recording recording;
  std::size_t next = 0;
};

namespace {

using cfsnav::flight::ObservationShape;

int Fail(const cfsnav::Status& status, char* error, size_t error_size) {
  if (error != nullptr && error_size > 0) std::snprintf(error, error_size, "%s", status.message().c_str());
  return -1;
}

// Runs `body` (returning 0 or Fail's -1); an exception (out of memory, say) becomes an error:
// none may cross into C.
template <typename Body>
int Guarded(char* error, size_t error_size, Body&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    return Fail(cfsnav::Internal(std::string("internal error: ") + e.what()), error, error_size);
  } catch (...) {
    return Fail(cfsnav::Internal("internal error"), error, error_size);
  }
}

cfsnav_camera CameraOf(const ObservationShape& s) {
  return {s.frames, s.height, s.width, s.horizontal_fov_deg, s.min_range, s.max_range};
}

void CopySetpoint(const cfsnav::flight::VelocitySetpoint& s, cfsnav_velocity_setpoint* out) {
  *out = {s.vx, s.vy, s.vz, s.yawspeed};
}

}  // namespace

extern "C" {

int cfsnav_policy_open(const char* path, const cfsnav_camera* expected, cfsnav_policy** policy, char* error,
                       size_t error_size) {
  if (path == nullptr || policy == nullptr) {
    return Fail(cfsnav::InvalidArgument("cfsnav_policy_open: path and policy must not be NULL"), error, error_size);
  }
  return Guarded(error, error_size, [&] {
    auto runtime = cfsnav::flight::PolicyRuntime::Open(path);
    if (!runtime.ok()) return Fail(runtime.status(), error, error_size);
    if (expected != nullptr) {
      const ObservationShape want{expected->frames,      expected->height,
                                  expected->width,       expected->horizontal_fov_deg,
                                  expected->min_range_m, expected->max_range_m};
      const cfsnav::Status fits = (*runtime)->CheckShape(want);
      if (!fits.ok()) return Fail(fits, error, error_size);
    }
    *policy = new cfsnav_policy{std::move(*runtime)};
    return 0;
  });
}

void cfsnav_policy_close(cfsnav_policy* policy) { delete policy; }

void cfsnav_policy_camera(const cfsnav_policy* policy, cfsnav_camera* camera) {
  *camera = CameraOf(policy->runtime->shape());
}

int cfsnav_policy_lateral(const cfsnav_policy* policy) { return policy->runtime->limits().lateral ? 1 : 0; }

int64_t cfsnav_policy_updates(const cfsnav_policy* policy) { return policy->runtime->source().updates; }

int cfsnav_policy_set_bf16(cfsnav_policy* policy, int bf16) {
  const auto choice =
      policy->runtime->SetPrecision(bf16 != 0 ? cfsnav::nn::Precision::kBf16 : cfsnav::nn::Precision::kFp32);
  return choice.precision == cfsnav::nn::Precision::kBf16 ? 1 : 0;
}

int cfsnav_policy_act(const cfsnav_policy* policy, int uavs, const float* depth_m, const float* goal_body,
                      const float* velocity, float* command, char* error, size_t error_size) {
  if (policy == nullptr || depth_m == nullptr || goal_body == nullptr || velocity == nullptr || command == nullptr) {
    return Fail(cfsnav::InvalidArgument("cfsnav_policy_act: no argument may be NULL"), error, error_size);
  }
  if (uavs < 1)
    return Fail(cfsnav::InvalidArgument("uavs is " + std::to_string(uavs) + ": at least 1"), error, error_size);
  return Guarded(error, error_size, [&] {
    const std::size_t n = static_cast<std::size_t>(uavs);
    const std::size_t depth = n * static_cast<std::size_t>(policy->runtime->depth_size());
    const cfsnav::Status acted = policy->runtime->Act(uavs, std::span(depth_m, depth), std::span(goal_body, 3 * n),
                                                      std::span(velocity, 3 * n), std::span(command, 3 * n));
    return acted.ok() ? 0 : Fail(acted, error, error_size);
  });
}

void cfsnav_px4_body_frd(const float command[3], int lateral, cfsnav_velocity_setpoint* setpoint) {
  const double c[3] = {command[0], command[1], command[2]};
  CopySetpoint(cfsnav::flight::BodyFrdSetpoint(c, lateral != 0), setpoint);
}

void cfsnav_px4_local_ned(const float command[3], int lateral, double yaw_ned, cfsnav_velocity_setpoint* setpoint) {
  const double c[3] = {command[0], command[1], command[2]};
  CopySetpoint(cfsnav::flight::LocalNedSetpoint(c, lateral != 0, yaw_ned), setpoint);
}

int cfsnav_recording_open(const char* path, cfsnav_recording** recording, cfsnav_camera* camera, char* error,
                          size_t error_size) {
  if (path == nullptr || recording == nullptr || camera == nullptr) {
    return Fail(cfsnav::InvalidArgument("cfsnav_recording_open: no argument may be NULL"), error, error_size);
  }
  return Guarded(error, error_size, [&] {
    auto bytes = cfsnav::ReadWholeFile(path);
    if (!bytes.ok()) return Fail(bytes.status(), error, error_size);
    auto parsed = cfsnav::obs::ParseRecording(*bytes, path);
    if (!parsed.ok()) return Fail(parsed.status(), error, error_size);
    const cfsnav::obs::RecordingHeader& h = parsed->header;
    *camera = {h.frames, h.height, h.width, h.horizontal_fov_deg, h.min_range, h.max_range};
    *recording = new cfsnav_recording{std::move(*parsed), 0};
    return 0;
  });
}

int cfsnav_recording_next(cfsnav_recording* recording, int* step, int* uav, float* depth_m, float goal[3],
                          float velocity[3], float command[3]) {
  if (recording->next >= recording->recording.steps.size()) return 0;
  const cfsnav::obs::RecordedStep& s = recording->recording.steps[recording->next++];
  *step = s.step;
  *uav = s.uav;
  std::memcpy(depth_m, s.depth_m.data(), sizeof(float) * s.depth_m.size());
  for (int k = 0; k < 3; ++k) {
    goal[k] = s.goal[k];
    velocity[k] = s.velocity[k];
    command[k] = s.command[k];
  }
  return 1;
}

void cfsnav_recording_close(cfsnav_recording* recording) { delete recording; }

}  // extern "C"
