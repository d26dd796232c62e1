// Tensors of cfsnav's networks (float32): batch-major Eigen matrices, one row per sample.
// Vectors are [N, D]. Images are [N, H*W*C] in NHWC order (channels last) *inside* the
// networks: with channels last, the 3 horizontal taps x C input channels of one output pixel
// are contiguous, so a 3x3 convolution is three GEMMs over an overlapping strided view of the
// input, with no im2col copy (conv_kernels.h). Observations arrive NCHW (stacked frames) and
// the first layer's im2col reads them in that order. Value types; thread-compatible.
#pragma once

#include <atomic>
#include <cstdint>

#include <omp.h>
#include <Eigen/Core>

namespace cfsnav::nn {

// float32 everywhere, except in the double-precision build of the same sources
// (CFSNAV_NN_DOUBLE) that the whole-loss gradient checks link: float32 rounding of a deep
// network's loss is larger than the finite differences those checks need.
#ifdef CFSNAV_NN_DOUBLE
using Scalar = double;
#else
using Scalar = float;
#endif

using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowVec = Eigen::Matrix<Scalar, 1, Eigen::Dynamic>;
using ColVec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

struct ImageShape {
  int h = 0;
  int w = 0;
  int c = 0;
  int size() const { return h * w * c; }
  bool operator==(const ImageShape&) const = default;
};

// Threads Eigen's GEMMs may use (process-wide). With OpenMP, Eigen otherwise takes every
// core; cfsnav's default is 1 (sac.num_threads, actor.num_threads): a second vCPU here is often
// not really free, and GEMM on two contended threads collapses to ~10 GFLOP/s.
// oneDNN (the bf16 mode, bf16.h) takes its threads from OpenMP: set there too.
inline void SetThreads(int n) {
  Eigen::setNbThreads(n);
  omp_set_num_threads(n);
}

// Floating-point operations of what the layers computed (a multiply-add counts 2), summed over
// all threads, for the benchmarks' GFLOP/s. Relaxed atomics: one add per layer call.
class FlopCounter {
 public:
  static void Add(double flops) { total_.fetch_add(static_cast<uint64_t>(flops), std::memory_order_relaxed); }
  static uint64_t Total() { return total_.load(std::memory_order_relaxed); }

 private:
  static inline std::atomic<uint64_t> total_{0};
};

}  // namespace cfsnav::nn
