// Where the networks' time goes, layer by layer and pass by pass (cfsnav-bench-learner
// --profile). While profiling is on, each Conv2d, ConvTranspose2d and Linear call adds its wall
// time to a table of the calling thread; off (the default), a layer call costs one relaxed
// atomic load. Enable is process-wide; each thread reads (Take) only the table it filled.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace cfsnav::nn {

class LayerProfile {
 public:
  enum Pass { kForward, kBackward };

  struct Row {
    std::string layer;  // its weight's name without ".weight", e.g. "encoder.conv0"
    double seconds[2] = {0, 0};
    int64_t calls[2] = {0, 0};
  };

  static void Enable(bool on);
  // This thread's rows since its last Take, in the order the layers first ran; clears them.
  static std::vector<Row> Take();

  // Times one pass of the layer whose weight is named `weight_name`, when profiling is on.
  class Scope {
   public:
    Scope(const std::string& weight_name, Pass pass);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    const std::string* name_ = nullptr;  // null: profiling was off at construction
    Pass pass_;
    std::chrono::steady_clock::time_point start_;
  };
};

}  // namespace cfsnav::nn
