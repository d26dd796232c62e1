/* cfsnav-replay-episode: replays an episode cfsnav-eval recorded (--record-observations) through
 * libcfsnav_policy, and prints each decision: the command the library computes, the command the
 * evaluation sent, and the library's command as a PX4 body-FRD velocity setpoint.
 *
 *   cfsnav-replay-episode POLICY RECORDING [--bf16]
 *
 * POLICY: a checkpoint file, a run directory or a raw file (cfsnav-export --format raw).
 * RECORDING: OUT/LABEL/SCENARIO/observations/episode-K.obs from cfsnav-eval. The last line gives
 * the decisions replayed and the largest difference from the recorded commands. Bad input (a
 * policy trained for another camera, a corrupt file): one line on stderr and exit 2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cfsnav/cfsnav_policy.h>

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4 || (argc == 4 && strcmp(argv[3], "--bf16") != 0)) {
    fprintf(stderr, "usage: %s POLICY RECORDING [--bf16]\n", argv[0]);
    return 2;
  }
  char error[1024];
  cfsnav_camera camera;
  cfsnav_recording* recording = NULL;
  if (cfsnav_recording_open(argv[2], &recording, &camera, error, sizeof(error)) != 0) {
    fprintf(stderr, "cfsnav-replay-episode: %s\n", error);
    return 2;
  }
  cfsnav_policy* policy = NULL;
  if (cfsnav_policy_open(argv[1], &camera, &policy, error, sizeof(error)) != 0) {
    fprintf(stderr, "cfsnav-replay-episode: %s\n", error);
    cfsnav_recording_close(recording);
    return 2;
  }
  const int bf16 = argc == 4 ? cfsnav_policy_set_bf16(policy, 1) : 0;
  const int lateral = cfsnav_policy_lateral(policy);
  printf("policy %s at update %lld (%s), camera %dx%dx%d, %s\n", argv[1], (long long)cfsnav_policy_updates(policy),
         bf16 ? "bf16" : "float32", camera.frames, camera.height, camera.width,
         lateral ? "commands [forward, climb, lateral]" : "commands [forward, climb, yaw rate]");
  printf("step uav  command (library)          command (recorded)         PX4 body FRD vx vy vz yawspeed\n");
  float* depth = malloc(sizeof(float) * (size_t)camera.frames * camera.height * camera.width);
  float goal[3], velocity[3], recorded[3], command[3];
  int step = 0, uav = 0, decisions = 0, status = 0;
  double largest = 0;
  while (cfsnav_recording_next(recording, &step, &uav, depth, goal, velocity, recorded) == 1) {
    if (cfsnav_policy_act(policy, 1, depth, goal, velocity, command, error, sizeof(error)) != 0) {
      fprintf(stderr, "cfsnav-replay-episode: step %d, UAV %d: %s\n", step, uav, error);
      status = 2;
      break;
    }
    cfsnav_velocity_setpoint frd;
    cfsnav_px4_body_frd(command, lateral, &frd);
    printf("%4d %3d  %8.5f %8.5f %8.5f  %8.5f %8.5f %8.5f  %7.4f %7.4f %7.4f %7.4f\n", step, uav, command[0],
           command[1], command[2], recorded[0], recorded[1], recorded[2], frd.vx, frd.vy, frd.vz, frd.yawspeed);
    for (int k = 0; k < 3; ++k) {
      const double d = fabs((double)command[k] - recorded[k]);
      if (d > largest) largest = d;
    }
    ++decisions;
  }
  if (status == 0) printf("replayed %d decisions; largest difference from the recorded commands %.3g\n", decisions, largest);
  free(depth);
  cfsnav_policy_close(policy);
  cfsnav_recording_close(recording);
  return status;
}
