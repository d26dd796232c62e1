// Linear: y = x W + b on [N, in] batches; weight [in, out], bias [1, out].
// Forward is const and thread-safe; Backward accumulates gradients (one thread at a time).
#pragma once

#include <string>

#include "common/nn/bf16.h"
#include "common/nn/parameter.h"

namespace cfsnav::nn {

class Linear {
 public:
  Linear(std::string name, int in_features, int out_features);

  void Forward(const Mat& x, Mat* y) const;
  // Accumulates dL/dW, dL/db; writes dL/dx when dx is not null.
  void Backward(const Mat& x, const Mat& dy, Mat* dx);

  ParameterList Parameters() { return {&weight_, &bias_}; }
  // kBf16: the products in bf16 with float32 accumulation (bf16.h), on batches of 32 rows or
  // more (smaller ones are bound by reading the weights); ask nn::ChoosePrecision first.
  void set_precision(Precision p) { precision_ = p; }
  Parameter& weight() { return weight_; }
  Parameter& bias() { return bias_; }
  int in_features() const { return static_cast<int>(weight_.value.rows()); }
  int out_features() const { return static_cast<int>(weight_.value.cols()); }

 private:
  bool UseBf16(Eigen::Index rows) const;

  Parameter weight_;
  Parameter bias_;
  Precision precision_ = Precision::kFp32;
};

}  // namespace cfsnav::nn
