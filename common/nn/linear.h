// Linear: y = x W + b on [N, in] batches; weight [in, out], bias [1, out].
// Forward is const and thread-safe; Backward accumulates gradients (one thread at a time).
#pragma once

#include <string>

#include "common/nn/parameter.h"

namespace cfsnav::nn {

class Linear {
 public:
  Linear(std::string name, int in_features, int out_features);

  void Forward(const Mat& x, Mat* y) const;
  // Accumulates dL/dW, dL/db; writes dL/dx when dx is not null.
  void Backward(const Mat& x, const Mat& dy, Mat* dx);

  ParameterList Parameters() { return {&weight_, &bias_}; }
  Parameter& weight() { return weight_; }
  Parameter& bias() { return bias_; }
  int in_features() const { return static_cast<int>(weight_.value.rows()); }
  int out_features() const { return static_cast<int>(weight_.value.cols()); }

 private:
  Parameter weight_;
  Parameter bias_;
};

}  // namespace cfsnav::nn
