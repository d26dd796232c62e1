// What a UAV observes and does, in the shapes every side agrees on: the owner of those shapes and
// of the depth frames' byte encoding. The camera, the policy network, the actor loop's batches,
// the wire checks, ingest and the replay buffer all take an ObservationSpec built by FromConfig
// (the config's camera section, its defaults included) instead of reading the config themselves.
//
//   observation = `frames` stacked depth frames of height x width, normalised to [0, 1]
//                 + kVectorObsDim values (goal in the body frame, own velocity)
//   action      = kActionDim values in [-1, 1] (forward speed, climb speed, yaw rate)
//   one frame on the wire and in replay: height * width values of depth_bits (8: a byte a
//                 pixel; 16: two bytes a pixel, little endian), FrameBytes() bytes
//
// A value type; its functions are pure and thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "config.pb.h"

namespace cfsnav::obs {

inline constexpr int kVectorObsDim = 6;  // goal in the body frame (3) + own velocity (3)
inline constexpr int kActionDim = 3;     // forward speed, climb speed, yaw rate

// Bytes of one frame of height x width at depth_bits (8 or 16): what ObservationSpec::FrameBytes
// and the wire decoder, which reads the shape a batch declares, both use.
std::size_t FrameBytes(int height, int width, int depth_bits);

struct ObservationSpec {
  // All zero until FromConfig (or a test) sets them: the shapes come from the config only.
  int frames = 0;  // depth frames stacked into one observation (camera.frame_stack)
  int height = 0, width = 0;
  int depth_bits = 0;  // 8 or 16

  static ObservationSpec FromConfig(const config::CameraConfig& camera);

  std::size_t Pixels() const;       // of one frame
  std::size_t StackValues() const;  // frames * Pixels(): one observation's image
  std::size_t FrameBytes() const;   // one encoded frame
  // One frame: `normalised` (Pixels() values, clipped to [0, 1]) to `bytes` (FrameBytes(), each
  // value rounded to the nearest of depth_bits), and back (k / (2^depth_bits - 1)).
  void Encode(std::span<const float> normalised, std::span<uint8_t> bytes) const;
  void Decode(std::span<const uint8_t> bytes, std::span<float> normalised) const;

  bool operator==(const ObservationSpec&) const = default;
};

}  // namespace cfsnav::obs
