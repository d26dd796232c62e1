#include "common/nn/conv2d.h"

#include <cassert>
#include <cstring>

#include "common/nn/layer_profile.h"

namespace cfsnav::nn {

Mat TransformTaps(const Mat& weight, int in_channels, bool rotate, bool transpose) {
  const int ci_n = in_channels;
  const int co_n = static_cast<int>(weight.cols());
  Mat out(transpose ? 9 * co_n : 9 * ci_n, transpose ? ci_n : co_n);
  for (int k = 0; k < 9; ++k) {
    const int dst_k = rotate ? 8 - k : k;
    const auto src = weight.middleRows(k * ci_n, ci_n);
    if (transpose) {
      out.middleRows(dst_k * co_n, co_n) = src.transpose();
    } else {
      out.middleRows(dst_k * ci_n, ci_n) = src;
    }
  }
  return out;
}

Conv2d::Conv2d(std::string name, int in_channels, int out_channels, int stride, Layout input_layout)
    : in_c_(in_channels),
      out_c_(out_channels),
      stride_(stride),
      layout_(input_layout),
      weight_(name + ".weight", 9 * in_channels, out_channels),
      bias_(name + ".bias", 1, out_channels) {
  assert(stride >= 1);
}

bf16::ConvShape Conv2d::Bf16Shape(ImageShape in, int batch) const {
  return {.batch = batch, .in = in, .out_c = out_c_, .stride = stride_, .in_layout = layout_};
}

ImageShape Conv2d::OutputShape(ImageShape in) const {
  return {(in.h - 3) / stride_ + 1, (in.w - 3) / stride_ + 1, out_c_};
}

void Conv2d::Forward(const Mat& x, ImageShape in, Mat* y) const {
  const LayerProfile::Scope timed(weight_.name, LayerProfile::kForward);
  assert(in.c == in_c_ && x.cols() == in.size());
  const ImageShape out = OutputShape(in);
  const auto n = x.rows();
  y->resize(n, out.size());
#ifndef CFSNAV_NN_DOUBLE
  if (precision_ == Precision::kBf16 && n > 0) {
    bf16::ConvForward(Bf16Shape(in, static_cast<int>(n)), x.data(), weight_.value.data(), bias_.value.data(),
                      y->data());
    return;
  }
#endif
  const RowVec bias = bias_.value;
  if (FastPath()) {
    Scalar* ext = Scratch(0, static_cast<std::size_t>(ExtendedRows(in.h, in.w)) * out_c_);
    for (Eigen::Index i = 0; i < n; ++i) {
      Correlate3x3Ext(x.row(i).data(), in.h, in.w, in_c_, weight_.value, ext);
      CompactExtended(ext, in.h, in.w, out_c_, &bias, y->row(i).data());
    }
    return;
  }
  const int pixels = out.h * out.w;
  Scalar* cols_data = Scratch(0, static_cast<std::size_t>(pixels) * 9 * in_c_);
  const Eigen::Map<const Mat> cols(cols_data, pixels, 9 * in_c_);
  for (Eigen::Index i = 0; i < n; ++i) {
    Im2col(x.row(i).data(), in, layout_, stride_, out.h, out.w, cols_data);
    Eigen::Map<Mat> yi(y->row(i).data(), pixels, out_c_);
    yi.noalias() = cols * weight_.value;
    yi.rowwise() += bias;
  }
  FlopCounter::Add(2.0 * n * pixels * 9 * in_c_ * out_c_);
}

void Conv2d::Backward(const Mat& x, ImageShape in, const Mat& dy, Mat* dx) {
  const LayerProfile::Scope timed(weight_.name, LayerProfile::kBackward);
  assert(dx == nullptr || layout_ == Layout::kNHWC);
  const ImageShape out = OutputShape(in);
  const auto n = x.rows();
  const int pixels = out.h * out.w;
  assert(dy.rows() == n && dy.cols() == out.size());
  if (dx != nullptr) dx->resize(n, in.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    bias_.grad += Eigen::Map<const Mat>(dy.row(i).data(), pixels, out_c_).colwise().sum();
  }
#ifndef CFSNAV_NN_DOUBLE
  if (precision_ == Precision::kBf16 && n > 0) {
    const bf16::ConvShape shape = Bf16Shape(in, static_cast<int>(n));
    bf16::ConvBackwardWeights(shape, x.data(), dy.data(), weight_.grad.data());
    if (dx != nullptr) bf16::ConvBackwardData(shape, dy.data(), weight_.value.data(), dx->data());
    return;
  }
#endif
  if (FastPath()) {
    Scalar* g_ext = Scratch(1, static_cast<std::size_t>(ExtendedRows(in.h, in.w)) * out_c_);
    const Mat w_rt = dx != nullptr ? TransformTaps(weight_.value, in_c_, true, true) : Mat();
    Scalar* padded = Scratch(2, static_cast<std::size_t>(in.h + 2) * (in.w + 2) * out_c_);
    Scalar* dx_ext = Scratch(3, static_cast<std::size_t>(ExtendedRows(in.h + 2, in.w + 2)) * in_c_);
    for (Eigen::Index i = 0; i < n; ++i) {
      ExpandToExtended(dy.row(i).data(), in.h, in.w, out_c_, g_ext);
      Correlate3x3WeightGrad(x.row(i).data(), in.h, in.w, in_c_, g_ext, out_c_, &weight_.grad);
      if (dx != nullptr) {
        // dL/dx is the full correlation of dy with the rotated, transposed kernel.
        PadImage(dy.row(i).data(), out.h, out.w, out_c_, 2, padded);
        Correlate3x3Ext(padded, in.h + 2, in.w + 2, out_c_, w_rt, dx_ext);
        CompactExtended(dx_ext, in.h + 2, in.w + 2, in_c_, nullptr, dx->row(i).data());
      }
    }
    return;
  }
  Scalar* cols_data = Scratch(0, static_cast<std::size_t>(pixels) * 9 * in_c_);
  Scalar* dcols_data = Scratch(1, static_cast<std::size_t>(pixels) * 9 * in_c_);
  const Eigen::Map<const Mat> cols(cols_data, pixels, 9 * in_c_);
  Eigen::Map<Mat> dcols(dcols_data, pixels, 9 * in_c_);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Map<const Mat> dyi(dy.row(i).data(), pixels, out_c_);
    Im2col(x.row(i).data(), in, layout_, stride_, out.h, out.w, cols_data);
    weight_.grad.noalias() += cols.transpose() * dyi;
    if (dx != nullptr) {
      dcols.noalias() = dyi * weight_.value.transpose();
      std::memset(dx->row(i).data(), 0, sizeof(Scalar) * in.size());
      Col2imAdd(dcols_data, out.h, out.w, stride_, in, dx->row(i).data());
    }
  }
  FlopCounter::Add(2.0 * n * pixels * 9 * in_c_ * out_c_ * (dx != nullptr ? 2 : 1));
}

}  // namespace cfsnav::nn
