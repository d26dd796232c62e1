#include "common/nn/conv_kernels.h"

#include <array>
#include <cassert>
#include <cstring>
#include <vector>

namespace cfsnav::nn {
namespace {

using ConstView = Eigen::Map<const Mat, 0, Eigen::OuterStride<>>;

}  // namespace

void Correlate3x3Ext(const Scalar* in, int h, int w, int c, const Mat& weight, Scalar* out_ext) {
  assert(weight.rows() == 9 * c);
  const int rows = ExtendedRows(h, w);
  const int co = static_cast<int>(weight.cols());
  Eigen::Map<Mat> out(out_ext, rows, co);
  for (int kh = 0; kh < 3; ++kh) {
    const ConstView taps(in + static_cast<std::ptrdiff_t>(kh) * w * c, rows, 3 * c, Eigen::OuterStride<>(c));
    if (kh == 0) {
      out.noalias() = taps * weight.middleRows(0, 3 * c);
    } else {
      out.noalias() += taps * weight.middleRows(kh * 3 * c, 3 * c);
    }
  }
  FlopCounter::Add(2.0 * (h - 2) * (w - 2) * co * 9 * c);
}

void Correlate3x3WeightGrad(const Scalar* in, int h, int w, int c, const Scalar* g_ext, int co, Mat* dweight) {
  assert(dweight->rows() == 9 * c && dweight->cols() == co);
  const int rows = ExtendedRows(h, w);
  const Eigen::Map<const Mat> g(g_ext, rows, co);
  for (int kh = 0; kh < 3; ++kh) {
    const ConstView taps(in + static_cast<std::ptrdiff_t>(kh) * w * c, rows, 3 * c, Eigen::OuterStride<>(c));
    dweight->middleRows(kh * 3 * c, 3 * c).noalias() += taps.transpose() * g;
  }
  FlopCounter::Add(2.0 * (h - 2) * (w - 2) * co * 9 * c);
}

void CompactExtended(const Scalar* ext, int h, int w, int co, const RowVec* bias, Scalar* out) {
  const int oh = h - 2, ow = w - 2;
  for (int y = 0; y < oh; ++y) {
    Eigen::Map<Mat> dst(out + static_cast<std::ptrdiff_t>(y) * ow * co, ow, co);
    const Eigen::Map<const Mat> src(ext + static_cast<std::ptrdiff_t>(y) * w * co, ow, co);
    if (bias != nullptr) {
      dst = src.rowwise() + *bias;
    } else {
      dst = src;
    }
  }
}

void ExpandToExtended(const Scalar* compact, int h, int w, int co, Scalar* ext) {
  const int oh = h - 2, ow = w - 2;
  for (int y = 0; y < oh; ++y) {
    Scalar* row = ext + static_cast<std::ptrdiff_t>(y) * w * co;
    std::memcpy(row, compact + static_cast<std::ptrdiff_t>(y) * ow * co, sizeof(Scalar) * ow * co);
    if (y + 1 < oh) std::memset(row + ow * co, 0, sizeof(Scalar) * 2 * co);
  }
}

void PadImage(const Scalar* in, int h, int w, int c, int pad, Scalar* out) {
  const int pw = w + 2 * pad;
  std::memset(out, 0, sizeof(Scalar) * static_cast<std::size_t>(h + 2 * pad) * pw * c);
  for (int y = 0; y < h; ++y) {
    std::memcpy(out + (static_cast<std::ptrdiff_t>(y + pad) * pw + pad) * c,
                in + static_cast<std::ptrdiff_t>(y) * w * c, sizeof(Scalar) * w * c);
  }
}

void Im2col(const Scalar* in, ImageShape s, Layout layout, int stride, int out_h, int out_w, Scalar* cols) {
  const int c = s.c;
  Scalar* dst = cols;
  for (int oy = 0; oy < out_h; ++oy) {
    for (int ox = 0; ox < out_w; ++ox) {
      for (int kh = 0; kh < 3; ++kh) {
        const int y = oy * stride + kh;
        for (int kw = 0; kw < 3; ++kw) {
          const int x = ox * stride + kw;
          if (layout == Layout::kNHWC) {
            std::memcpy(dst, in + (static_cast<std::ptrdiff_t>(y) * s.w + x) * c, sizeof(Scalar) * c);
          } else {
            for (int ci = 0; ci < c; ++ci) dst[ci] = in[(static_cast<std::ptrdiff_t>(ci) * s.h + y) * s.w + x];
          }
          dst += c;
        }
      }
    }
  }
}

void Col2imAdd(const Scalar* cols, int out_h, int out_w, int stride, ImageShape s, Scalar* img) {
  const int c = s.c;
  const Scalar* src = cols;
  for (int oy = 0; oy < out_h; ++oy) {
    for (int ox = 0; ox < out_w; ++ox) {
      for (int kh = 0; kh < 3; ++kh) {
        for (int kw = 0; kw < 3; ++kw) {
          Scalar* dst = img + (static_cast<std::ptrdiff_t>(oy * stride + kh) * s.w + ox * stride + kw) * c;
          for (int ci = 0; ci < c; ++ci) dst[ci] += src[ci];
          src += c;
        }
      }
    }
  }
}

Scalar* Scratch(int slot, std::size_t n) {
  // Re-used, never shrunk: re-allocating MB-sized buffers per call costs page faults here.
  thread_local std::array<std::vector<Scalar>, 6> buffers;
  auto& b = buffers.at(static_cast<std::size_t>(slot));
  if (b.size() < n) b.resize(n);
  return b.data();
}

}  // namespace cfsnav::nn
