// Conv2d: 3x3 kernels, any stride, no padding, on NHWC image batches ([N, H*W*C], tensor.h).
// Stride 1 on NHWC input takes the GEMM-over-overlapping-views path of conv_kernels.h; other
// strides, or NCHW input (the observation stack), take im2col. Owns its weight [9*C_in, C_out]
// and bias [1, C_out]. Forward is const and thread-safe; Backward accumulates gradients and must
// not run concurrently with another Backward of the same layer.
#pragma once

#include <string>

#include "common/nn/bf16.h"
#include "common/nn/conv_kernels.h"
#include "common/nn/parameter.h"

namespace cfsnav::nn {

class Conv2d {
 public:
  Conv2d(std::string name, int in_channels, int out_channels, int stride, Layout input_layout = Layout::kNHWC);

  ImageShape OutputShape(ImageShape in) const;
  // y: [N, OutputShape(in).size()], NHWC.
  void Forward(const Mat& x, ImageShape in, Mat* y) const;
  // Accumulates dL/dweight and dL/dbias; writes dL/dx when dx is not null (NHWC input only).
  void Backward(const Mat& x, ImageShape in, const Mat& dy, Mat* dx);

  ParameterList Parameters() { return {&weight_, &bias_}; }
  // kBf16: the products in bf16 with float32 accumulation (bf16.h); ask nn::ChoosePrecision first.
  void set_precision(Precision p) { precision_ = p; }
  Parameter& weight() { return weight_; }
  Parameter& bias() { return bias_; }
  int in_channels() const { return in_c_; }
  int out_channels() const { return out_c_; }

 private:
  bool FastPath() const { return stride_ == 1 && layout_ == Layout::kNHWC; }
  bf16::ConvShape Bf16Shape(ImageShape in, int batch) const;

  int in_c_, out_c_, stride_;
  Layout layout_;
  Parameter weight_;
  Parameter bias_;
  Precision precision_ = Precision::kFp32;
};

// Tap re-arrangements of a [9*C_in, C_out] kernel used to express gradients and transposed
// convolutions as forward correlations: `rotate` flips both spatial axes (k -> 8-k);
// `transpose` swaps the channel roles, giving [9*C_out, C_in].
Mat TransformTaps(const Mat& weight, int in_channels, bool rotate, bool transpose);

}  // namespace cfsnav::nn
