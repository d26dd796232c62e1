// LayerNorm over the features of [N, D] batches, with learned gain and bias (torch semantics,
// eps 1e-5). The caller keeps a LayerNormCache per forward so several forwards may be in flight.
// Forward is const and thread-safe; Backward accumulates gradients (one thread at a time).
#pragma once

#include <string>

#include "common/nn/parameter.h"

namespace cfsnav::nn {

struct LayerNormCache {
  Mat normalized;  // (x - mean) / sqrt(var + eps)
  ColVec inv_std;  // per row
};

class LayerNorm {
 public:
  static constexpr Scalar kDefaultEps = Scalar(1e-5);
  LayerNorm(std::string name, int features, Scalar eps = kDefaultEps);

  void Forward(const Mat& x, Mat* y, LayerNormCache* cache) const;
  void Backward(const LayerNormCache& cache, const Mat& dy, Mat* dx);

  ParameterList Parameters() { return {&gain_, &bias_}; }

 private:
  Scalar eps_;
  Parameter gain_;
  Parameter bias_;
};

}  // namespace cfsnav::nn
