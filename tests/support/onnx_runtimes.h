// The runtimes cfsnav did not write, as the flight tests call them: OpenCV's DNN module on an
// exported ONNX model, and python3-onnx's checker and shape inference (tests/support/check_onnx.py,
// run by Debian's /usr/bin/python3: CFSNAV_ONNX_PYTHON). Test-only; thread-compatible.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>

namespace cfsnav::testing {

// OpenCV's commands for `uavs` observations (depth [uavs, frames, height, width] in metres,
// goal and velocity [uavs, 3]): [uavs * 3] values.
inline std::vector<float> OpenCvCommands(cv::dnn::Net& net, int uavs, int frames, int height, int width,
                                         const std::vector<float>& depth, const std::vector<float>& goal,
                                         const std::vector<float>& velocity) {
  const int depth_dims[] = {uavs, frames, height, width};
  cv::Mat depth_blob(4, depth_dims, CV_32F, const_cast<float*>(depth.data()));
  cv::Mat goal_blob(uavs, 3, CV_32F, const_cast<float*>(goal.data()));
  cv::Mat velocity_blob(uavs, 3, CV_32F, const_cast<float*>(velocity.data()));
  net.setInput(depth_blob, "depth");
  net.setInput(goal_blob, "goal");
  net.setInput(velocity_blob, "velocity");
  const cv::Mat out = net.forward("command");
  const float* p = out.ptr<float>();
  return std::vector<float>(p, p + static_cast<std::size_t>(uavs) * 3);
}

// check_onnx.py's output on `models`, and whether it accepted every one.
inline bool PythonOnnxAccepts(const std::vector<std::string>& models, std::string* output) {
  std::string command = std::string(CFSNAV_ONNX_PYTHON) + " " + CFSNAV_SOURCE_DIR + "/tests/support/check_onnx.py";
  for (const std::string& m : models) command += " '" + m + "'";
  command += " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return false;
  char buffer[512];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) *output += buffer;
  return pclose(pipe) == 0;
}

}  // namespace cfsnav::testing
