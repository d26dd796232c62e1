#include "common/nn/conv_transpose2d.h"

#include <cassert>
#include <cstring>

#include "common/nn/conv2d.h"
#include "common/nn/layer_profile.h"

namespace cfsnav::nn {

ConvTranspose2d::ConvTranspose2d(std::string name, int in_channels, int out_channels, int stride, int output_padding)
    : in_c_(in_channels),
      out_c_(out_channels),
      stride_(stride),
      output_padding_(output_padding),
      weight_(name + ".weight", 9 * in_channels, out_channels),
      bias_(name + ".bias", 1, out_channels) {
  assert(stride >= 1 && output_padding >= 0 && output_padding < stride);
}

ImageShape ConvTranspose2d::OutputShape(ImageShape in) const {
  return {(in.h - 1) * stride_ + 3 + output_padding_, (in.w - 1) * stride_ + 3 + output_padding_, out_c_};
}

bf16::ConvShape ConvTranspose2d::Bf16Shape(ImageShape in, int batch) const {
  return {.batch = batch, .in = OutputShape(in), .out_c = in_c_, .stride = stride_, .taps = bf16::TapOrder::kOutIn};
}

Mat ConvTranspose2d::FlatWeight() const {
  Mat flat(in_c_, 9 * out_c_);
  for (int k = 0; k < 9; ++k) flat.middleCols(k * out_c_, out_c_) = weight_.value.middleRows(k * in_c_, in_c_);
  return flat;
}

void ConvTranspose2d::Forward(const Mat& x, ImageShape in, Mat* y) const {
  const LayerProfile::Scope timed(weight_.name, LayerProfile::kForward);
  assert(in.c == in_c_ && x.cols() == in.size());
  const ImageShape out = OutputShape(in);
  const auto n = x.rows();
  y->resize(n, out.size());
  const RowVec bias = bias_.value;
#ifndef CFSNAV_NN_DOUBLE
  if (precision_ == Precision::kBf16 && n > 0) {
    bf16::ConvBackwardData(Bf16Shape(in, static_cast<int>(n)), x.data(), weight_.value.data(), y->data());
    Eigen::Map<Mat>(y->data(), n * out.h * out.w, out_c_).rowwise() += bias;
    return;
  }
#endif
  if (stride_ == 1) {
    const Mat w_rot = TransformTaps(weight_.value, in_c_, true, false);
    Scalar* padded = Scratch(0, static_cast<std::size_t>(in.h + 4) * (in.w + 4) * in_c_);
    Scalar* ext = Scratch(1, static_cast<std::size_t>(ExtendedRows(in.h + 4, in.w + 4)) * out_c_);
    for (Eigen::Index i = 0; i < n; ++i) {
      PadImage(x.row(i).data(), in.h, in.w, in_c_, 2, padded);
      Correlate3x3Ext(padded, in.h + 4, in.w + 4, in_c_, w_rot, ext);
      CompactExtended(ext, in.h + 4, in.w + 4, out_c_, &bias, y->row(i).data());
    }
    return;
  }
  const int pixels = in.h * in.w;
  const Mat flat = FlatWeight();
  Scalar* cols_data = Scratch(0, static_cast<std::size_t>(pixels) * 9 * out_c_);
  Eigen::Map<Mat> cols(cols_data, pixels, 9 * out_c_);
  for (Eigen::Index i = 0; i < n; ++i) {
    cols.noalias() = Eigen::Map<const Mat>(x.row(i).data(), pixels, in_c_) * flat;
    Eigen::Map<Mat> yi(y->row(i).data(), out.h * out.w, out_c_);
    yi.rowwise() = bias;
    Col2imAdd(cols_data, in.h, in.w, stride_, out, y->row(i).data());
  }
  FlopCounter::Add(2.0 * n * pixels * 9 * in_c_ * out_c_);
}

void ConvTranspose2d::Backward(const Mat& x, ImageShape in, const Mat& dy, Mat* dx) {
  const LayerProfile::Scope timed(weight_.name, LayerProfile::kBackward);
  const ImageShape out = OutputShape(in);
  const auto n = x.rows();
  assert(dy.rows() == n && dy.cols() == out.size());
  if (dx != nullptr) dx->resize(n, in.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    bias_.grad += Eigen::Map<const Mat>(dy.row(i).data(), out.h * out.w, out_c_).colwise().sum();
  }
#ifndef CFSNAV_NN_DOUBLE
  if (precision_ == Precision::kBf16 && n > 0) {
    // The transposed convolution's input is its convolution's output: roles swap.
    const bf16::ConvShape shape = Bf16Shape(in, static_cast<int>(n));
    bf16::ConvBackwardWeights(shape, dy.data(), x.data(), weight_.grad.data());
    if (dx != nullptr) bf16::ConvForward(shape, dy.data(), weight_.value.data(), nullptr, dx->data());
    return;
  }
#endif
  if (stride_ == 1) {
    // dW_k[ci, co] = sum_p x[p, ci] dy[p + k, co]: the conv weight gradient with the roles of
    // input and output swapped, hence accumulated as [9*C_out, C_in] and transposed per tap.
    Mat swapped = Mat::Zero(9 * out_c_, in_c_);
    const Mat w_t = dx != nullptr ? TransformTaps(weight_.value, in_c_, false, true) : Mat();
    Scalar* x_ext = Scratch(0, static_cast<std::size_t>(ExtendedRows(out.h, out.w)) * in_c_);
    Scalar* dx_ext = Scratch(1, static_cast<std::size_t>(ExtendedRows(out.h, out.w)) * in_c_);
    for (Eigen::Index i = 0; i < n; ++i) {
      ExpandToExtended(x.row(i).data(), out.h, out.w, in_c_, x_ext);
      Correlate3x3WeightGrad(dy.row(i).data(), out.h, out.w, out_c_, x_ext, in_c_, &swapped);
      if (dx != nullptr) {
        Correlate3x3Ext(dy.row(i).data(), out.h, out.w, out_c_, w_t, dx_ext);
        CompactExtended(dx_ext, out.h, out.w, in_c_, nullptr, dx->row(i).data());
      }
    }
    weight_.grad += TransformTaps(swapped, out_c_, false, true);
    return;
  }
  const int pixels = in.h * in.w;
  const Mat flat = FlatWeight();
  Mat dflat = Mat::Zero(in_c_, 9 * out_c_);
  Scalar* dcols_data = Scratch(0, static_cast<std::size_t>(pixels) * 9 * out_c_);
  const Eigen::Map<const Mat> dcols(dcols_data, pixels, 9 * out_c_);
  for (Eigen::Index i = 0; i < n; ++i) {
    Im2col(dy.row(i).data(), out, Layout::kNHWC, stride_, in.h, in.w, dcols_data);
    const Eigen::Map<const Mat> xi(x.row(i).data(), pixels, in_c_);
    dflat.noalias() += xi.transpose() * dcols;
    if (dx != nullptr) {
      Eigen::Map<Mat>(dx->row(i).data(), pixels, in_c_).noalias() = dcols * flat.transpose();
    }
  }
  for (int k = 0; k < 9; ++k) weight_.grad.middleRows(k * in_c_, in_c_) += dflat.middleCols(k * out_c_, out_c_);
  FlopCounter::Add(2.0 * n * pixels * 9 * in_c_ * out_c_ * (dx != nullptr ? 2 : 1));
}

}  // namespace cfsnav::nn
