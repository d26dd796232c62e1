// A recorded episode's observations (cfsnav-eval --record-observations): per step and UAV, the
// depth stack in metres as the camera model gives it, the goal in the body frame, the velocity,
// and the command the policy sent. What the exported policy's checks and the policy library's
// replay example feed back in. The one owner of the file format; little-endian:
//   header   "CFSNVOBS", uint32 version (1), int32 frames, height, width, episode,
//            uint64 episode seed, float64 horizontal field of view (degrees), min range, max range (m)
//   records  int32 step, int32 uav, float32 depth[frames*height*width] (NCHW: frame, row,
//            column), float32 goal[3], velocity[3], command[3]
// Pure functions and value types; thread-compatible.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/util/status.h"

namespace cfsnav::obs {

struct RecordingHeader {
  int frames = 0, height = 0, width = 0;
  int episode = 0;
  uint64_t episode_seed = 0;
  double horizontal_fov_deg = 0, min_range = 0, max_range = 0;
  int depth_size() const { return frames * height * width; }
};

struct RecordedStep {
  int step = 0, uav = 0;
  std::vector<float> depth_m;
  std::array<float, 3> goal{}, velocity{}, command{};
};

struct Recording {
  RecordingHeader header;
  std::vector<RecordedStep> steps;
};

// The file's bytes: the header, then one record per step (sizes as the header says).
std::string RecordingBytes(const Recording& recording);
// kInvalidArgument naming `name` and what is wrong: the magic, the version, a dimension out of
// [1, 4096] (named), a range or field of view that is not positive and finite, a truncated record
// (its index), a record's UAV or step below 0.
Expected<Recording> ParseRecording(std::string_view bytes, const std::string& name);

}  // namespace cfsnav::obs
