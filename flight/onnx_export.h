// The deterministic actor as an ONNX model (cfsnav-export --format onnx), over Debian's ONNX
// schema (libonnx-dev's onnx.proto, compiled with the project's protobuf; idl/CMakeLists.txt).
// Opset 13, IR version 7: what OpenCV 4.6's DNN importer and python3-onnx 1.12 both accept.
// N is the batch the model is exported for (cfsnav-export --batch): a number, or the symbolic
// "N" for --batch 0. OpenCV 4.6 imports only the first: with a symbolic batch its importer gives
// the convolutional path and the goal different batch dimensions and refuses the Concat. (It runs
// a fixed-batch model on other batch sizes too; runtimes that check shapes do not.)
//   inputs   depth     [N, frames, height, width] float, metres (the camera model's z-depth)
//            goal      [N, 3] float, the goal in the body frame (m; x forward, y left, z up)
//            velocity  [N, 3] float, the UAV's velocity in the command's units
//   output   command   [N, 3] float, [forward m/s, climb m/s, yaw rate rad/s] (or lateral m/s)
// The graph: depth normalised as the camera model does (affine, then clipped to [0, 1] by Relu:
// OpenCV 4.6 takes no opset-11 Clip); the conv
// trunk (Conv, Relu; NCHW, so the encoder head's weight rows are reordered from the trunk's NHWC
// flattening); Gemm, a LayerNorm spelled as Gemm (the centring matrix), Mul, Gemm (the mean of
// the squares), Add, Sqrt and Div (OpenCV 4.6 has no LayerNormalization, which came in 4.7, and
// refuses a broadcast [N, 1] divisor), Tanh; the CFS masks as constant Mul at the
// deterministic policy's values, none for SAC+RAE; Concat with goal and velocity; the MLP
// (Gemm, Relu); the mean's Tanh; and command = action * scale + offset (action_command.h).
// Metadata: ExportMetadata(). Pure; thread-compatible.
#pragma once

#include <string>

#include "common/util/status.h"
#include "flight/policy_runtime.h"

namespace cfsnav::flight {

inline constexpr int kOnnxOpset = 13;
inline constexpr int kOnnxIrVersion = 7;

// The serialised ModelProto for `batch` UAVs per call, 0 for a symbolic batch; kInvalidArgument
// for a negative batch.
Expected<std::string> OnnxModelBytes(PolicyRuntime& runtime, int batch);

}  // namespace cfsnav::flight
