// The bf16 precision mode of the layers (sac.precision, actor.precision): 3x3 convolutions
// (forward, backward data, backward weights) and matrix products on float32 tensors, computed
// by oneDNN with bf16 operands and float32 accumulation. Only the operands are rounded, here, on
// the way in: weights, gradients, outputs and everything around these calls (master weights,
// Adam, losses, the CFS masks) stay float32.
//
// Owns the oneDNN engine, stream, primitives and operand buffers, one set per thread
// (thread_local): every call is thread-safe, and each thread builds a shape's primitive once.
// Whether bf16 runs at all is oneDNN's view of the CPU (its effective ISA, which the
// environment variable DNNL_MAX_CPU_ISA caps: that is how a test forces the fallback).
#pragma once

#include <string>

#include "common/nn/conv_kernels.h"
#include "common/nn/tensor.h"

namespace cfsnav::nn {

enum class Precision { kFp32, kBf16 };

struct PrecisionChoice {
  Precision precision = Precision::kFp32;
  std::string fallback;  // why kBf16 was asked for and kFp32 given; empty otherwise
};

// kBf16 where this CPU computes bf16 natively (AVX-512 BF16 or AMX), kFp32 otherwise, and in
// the float64 build (the gradient checks').
PrecisionChoice ChoosePrecision(Precision asked);

namespace bf16 {

bool Supported();

// How a 3x3 kernel's taps are stored: a float [9*A, B] matrix with row (kh*3 + kw)*A + a.
enum class TapOrder {
  kInOut,  // A = the convolution's input channels, B = its output channels (Conv2d)
  kOutIn,  // A = output channels, B = input channels (ConvTranspose2d: the conv it transposes)
};

// A 3x3 convolution (a correlation) of a batch: src `in` -> dst OutShape(), both NHWC except
// that src may be NCHW as the input of ConvForward and ConvBackwardWeights.
struct ConvShape {
  int batch = 0;
  ImageShape in;
  int out_c = 0;
  int stride = 1;
  int pad = 0;  // zeros on all four sides of src
  Layout in_layout = Layout::kNHWC;
  TapOrder taps = TapOrder::kInOut;
  ImageShape OutShape() const;
};

// y = conv(x, weight) (+ bias [out_c] when not null).
void ConvForward(const ConvShape& s, const float* x, const float* weight, const float* bias, float* y);
// dx = the gradient of the input for the output's gradient dy (overwritten; NHWC src only).
// It is also ConvTranspose2d's forward. Where (in - 3 + 2 pad) is not a multiple of the stride
// (the transposed convolution's output padding), src's last rows and columns get no taps.
void ConvBackwardData(const ConvShape& s, const float* dy, const float* weight, float* dx);
// dweight += the kernel's gradient.
void ConvBackwardWeights(const ConvShape& s, const float* x, const float* dy, float* dweight);

// c = op(a) op(b), plus c when accumulate. op(a) is [m, k]: a is stored row-major as [m, k],
// or as [k, m] when transpose_a; likewise b, [k, n] or stored [n, k]. c is [m, n] row-major.
void MatMul(const float* a, bool transpose_a, const float* b, bool transpose_b, int m, int n, int k, float* c,
            bool accumulate);

}  // namespace bf16
}  // namespace cfsnav::nn
