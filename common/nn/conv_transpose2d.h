// ConvTranspose2d: 3x3 kernels, any stride, optional output padding, on NHWC image batches;
// the decoder's layers (torch semantics: out = (in - 1) * stride + 3 + output_padding).
// Weight [9*C_in, C_out]: input pixel p adds x[p] * W_k to output pixel stride*p + k.
// Stride 1 is computed as a forward correlation of the padded input with the rotated kernel
// (conv_kernels.h fast path); other strides scatter GEMM columns with col2im.
// Forward is const and thread-safe; Backward must not run concurrently on the same layer.
#pragma once

#include <string>

#include "common/nn/bf16.h"
#include "common/nn/conv_kernels.h"
#include "common/nn/parameter.h"

namespace cfsnav::nn {

class ConvTranspose2d {
 public:
  ConvTranspose2d(std::string name, int in_channels, int out_channels, int stride, int output_padding = 0);

  ImageShape OutputShape(ImageShape in) const;
  void Forward(const Mat& x, ImageShape in, Mat* y) const;
  // Accumulates dL/dweight and dL/dbias; writes dL/dx when dx is not null.
  void Backward(const Mat& x, ImageShape in, const Mat& dy, Mat* dx);

  ParameterList Parameters() { return {&weight_, &bias_}; }
  // kBf16: the products in bf16 with float32 accumulation (bf16.h); ask nn::ChoosePrecision first.
  void set_precision(Precision p) { precision_ = p; }
  Parameter& weight() { return weight_; }
  Parameter& bias() { return bias_; }

 private:
  // [C_in, 9*C_out]: column k*C_out + co; the im2col-path view of the weight.
  Mat FlatWeight() const;
  // The convolution this layer transposes, whose input is this layer's output (bf16 mode).
  bf16::ConvShape Bf16Shape(ImageShape in, int batch) const;

  int in_c_, out_c_, stride_, output_padding_;
  Parameter weight_;
  Parameter bias_;
  Precision precision_ = Precision::kFp32;
};

}  // namespace cfsnav::nn
