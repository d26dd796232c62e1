/* libcfsnav_policy: a policy cfsnav trained, flown outside the simulator. C API.
 *
 * Open a learner checkpoint (a ckpt-*.pb file or a run directory) or a raw policy file
 * (cfsnav-export --format raw), then call cfsnav_policy_act() with each UAV's observation:
 *   depth     frames x height x width float depths in metres (the front camera's z-depth,
 *             NCHW: frame, row, column; the newest frame last, as cfsnav stacks them)
 *   goal      the goal in the body frame, m (x forward, y left, z up: FLU)
 *   velocity  the UAV's velocity in the command's units (forward m/s, climb m/s, yaw rate rad/s
 *             positive left; or lateral m/s positive left in the LATERAL action mode)
 * and it writes the command, [forward m/s, climb m/s, yaw rate rad/s] (or lateral m/s), which
 * cfsnav_px4_body_frd() and cfsnav_px4_local_ned() turn into PX4/MAVLink velocity setpoints.
 *
 * Every function that can fail returns 0 on success and -1 otherwise, with one line in
 * `error` (at most error_size bytes, NUL-terminated; NULL to ignore) naming the field and the value.
 * A policy handle may be used by several threads at once for cfsnav_policy_act(); the other
 * calls on a handle must not run beside it. Nothing here links DDS, Bullet or EGL.
 *
 * The library reads checkpoints and configs with protobuf (the system's libprotobuf), and its
 * types (files config.proto, options.proto, checkpoint.proto, ... of package cfsnav) are
 * registered in the process's protobuf descriptor pool when it loads: a program that links
 * cfsnav's static libraries, or has .proto files of those names, aborts at start ("File already
 * exists in database"). */
#ifndef CFSNAV_POLICY_H_
#define CFSNAV_POLICY_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CFSNAV_POLICY_API __attribute__((visibility("default")))

typedef struct cfsnav_policy cfsnav_policy;
typedef struct cfsnav_recording cfsnav_recording;

/* The camera a policy was trained with; a caller's camera must match it. */
typedef struct {
  int frames, height, width;
  double horizontal_fov_deg, min_range_m, max_range_m;
} cfsnav_camera;

/* A velocity setpoint: m/s in its frame, and yawspeed in rad/s about the down axis. */
typedef struct {
  double vx, vy, vz, yawspeed;
} cfsnav_velocity_setpoint;

/* expected: NULL, or the caller's camera: a policy trained for another is refused, naming the
 * first field that differs. */
CFSNAV_POLICY_API int cfsnav_policy_open(const char* path, const cfsnav_camera* expected, cfsnav_policy** policy,
                                         char* error, size_t error_size);
CFSNAV_POLICY_API void cfsnav_policy_close(cfsnav_policy* policy);
CFSNAV_POLICY_API void cfsnav_policy_camera(const cfsnav_policy* policy, cfsnav_camera* camera);
/* 1 when the third command is a lateral speed (action mode LATERAL), 0 for a yaw rate. */
CFSNAV_POLICY_API int cfsnav_policy_lateral(const cfsnav_policy* policy);
/* Learner updates behind the policy. */
CFSNAV_POLICY_API int64_t cfsnav_policy_updates(const cfsnav_policy* policy);
/* Inference in bf16 (bf16 != 0) where this CPU computes bf16 natively, else float32. Returns
 * 1 when bf16 is in effect, 0 otherwise. */
CFSNAV_POLICY_API int cfsnav_policy_set_bf16(cfsnav_policy* policy, int bf16);
/* uavs observations in, 3 * uavs command values out. A non-finite input is an error: the
 * command is never NaN. */
CFSNAV_POLICY_API int cfsnav_policy_act(const cfsnav_policy* policy, int uavs, const float* depth_m,
                                        const float* goal_body, const float* velocity, float* command, char* error,
                                        size_t error_size);

/* The command in PX4's body FRD frame, and in the local NED frame for the heading yaw_ned (rad,
 * clockwise from north). lateral: cfsnav_policy_lateral(). */
CFSNAV_POLICY_API void cfsnav_px4_body_frd(const float command[3], int lateral, cfsnav_velocity_setpoint* setpoint);
CFSNAV_POLICY_API void cfsnav_px4_local_ned(const float command[3], int lateral, double yaw_ned,
                                            cfsnav_velocity_setpoint* setpoint);

/* An episode cfsnav-eval --record-observations recorded: its camera, then one record per step
 * and UAV. cfsnav_recording_next() returns 1 with a record, 0 at the end; depth_m holds
 * camera.frames * height * width values. */
CFSNAV_POLICY_API int cfsnav_recording_open(const char* path, cfsnav_recording** recording, cfsnav_camera* camera,
                                            char* error, size_t error_size);
CFSNAV_POLICY_API int cfsnav_recording_next(cfsnav_recording* recording, int* step, int* uav, float* depth_m,
                                            float goal[3], float velocity[3], float command[3]);
CFSNAV_POLICY_API void cfsnav_recording_close(cfsnav_recording* recording);

#ifdef __cplusplus
}
#endif

#endif /* CFSNAV_POLICY_H_ */
