// The bf16 precision mode of each layer against its float32 computation, forward and
// backward, on the shapes the networks use (the first encoder layer: NCHW, stride 2; the
// trunk: stride 1; the decoder: stride 1 and 2 with output padding).
//
// Bound: ||bf16 - fp32|| / ||fp32|| <= 1e-2 for y, dx, dW (Frobenius norms), and the bias
// gradient (computed in float32 in both modes) within float32 rounding. bf16 keeps 8 bits of
// mantissa: rounding both operands of a product costs up to 2 x 2^-9 relative per term,
// and over sums of many random-signed terms the error of a sum is about 2e-3 of its size
// (measured: 1.6e-3 to 2.7e-3 on these shapes).
#include "common/nn/bf16.h"

#include <gtest/gtest.h>

#include "common/nn/conv2d.h"
#include "common/nn/conv_transpose2d.h"
#include "common/nn/linear.h"
#include "layer_test_util.h"

namespace cfsnav::nn {
namespace {

using testing::RandomMat;

constexpr double kBound = 1e-2;

double RelativeError(const Mat& got, const Mat& want) {
  return (got - want).cast<double>().norm() / std::max(1e-30, want.cast<double>().norm());
}

// Runs forward and backward of `layer` once in precision p on the same x and dy.
struct Outputs {
  Mat y, dx, dw, db;
};

template <typename Layer, typename Forward, typename Backward>
Outputs RunIn(Layer* layer, Precision p, const Forward& forward, const Backward& backward, const Mat& dy_seed) {
  layer->set_precision(p);
  layer->weight().grad.setZero();
  layer->bias().grad.setZero();
  Outputs o;
  forward(&o.y);
  EXPECT_EQ(o.y.size(), dy_seed.size());
  backward(dy_seed.reshaped<Eigen::RowMajor>(o.y.rows(), o.y.cols()).eval(), &o.dx);
  o.dw = layer->weight().grad;
  o.db = layer->bias().grad;
  return o;
}

void ExpectClose(const Outputs& bf, const Outputs& fp, bool has_dx) {
  EXPECT_LT(RelativeError(bf.y, fp.y), kBound);
  if (has_dx) EXPECT_LT(RelativeError(bf.dx, fp.dx), kBound);
  EXPECT_LT(RelativeError(bf.dw, fp.dw), kBound);
  EXPECT_LT(RelativeError(bf.db, fp.db), 1e-5);
  // Not the same numbers: the bf16 path ran.
  EXPECT_GT(RelativeError(bf.y, fp.y), 1e-6);
}

struct ConvCase {
  int h, w, cin, cout, stride;
  Layout layout;
};

class Bf16ConvTest : public ::testing::TestWithParam<ConvCase> {
  void SetUp() override {
    if (!bf16::Supported()) GTEST_SKIP() << "this CPU lacks AVX-512 BF16 (the fallback has its own test)";
  }
};

TEST_P(Bf16ConvTest, Conv2dStaysWithinTheBoundOfFloat32) {
  const ConvCase c = GetParam();
  std::mt19937_64 rng(11);
  Conv2d layer("conv", c.cin, c.cout, c.stride, c.layout);
  layer.weight().value = RandomMat(9 * c.cin, c.cout, &rng, 0.2f);
  layer.bias().value = RandomMat(1, c.cout, &rng);
  const ImageShape in{c.h, c.w, c.cin};
  const Mat x = RandomMat(5, in.size(), &rng);
  const Mat dy = RandomMat(5, layer.OutputShape(in).size(), &rng);
  const bool has_dx = c.layout == Layout::kNHWC;
  const auto forward = [&](Mat* y) { layer.Forward(x, in, y); };
  const auto backward = [&](const Mat& g, Mat* dx) { layer.Backward(x, in, g, has_dx ? dx : nullptr); };
  const Outputs fp = RunIn(&layer, Precision::kFp32, forward, backward, dy);
  const Outputs bf = RunIn(&layer, Precision::kBf16, forward, backward, dy);
  ExpectClose(bf, fp, has_dx);
}

INSTANTIATE_TEST_SUITE_P(Shapes, Bf16ConvTest,
                         ::testing::Values(ConvCase{21, 19, 3, 8, 2, Layout::kNCHW},  // the first encoder layer
                                           ConvCase{9, 10, 8, 16, 1, Layout::kNHWC},  // the trunk
                                           ConvCase{7, 8, 5, 4, 2, Layout::kNHWC}));

TEST(Bf16ConvTransposeTest, StaysWithinTheBoundOfFloat32) {
  if (!bf16::Supported()) GTEST_SKIP() << "this CPU lacks AVX-512 BF16 (the fallback has its own test)";
  for (const ConvCase c : {ConvCase{9, 10, 8, 16, 1, Layout::kNHWC}, ConvCase{7, 8, 5, 4, 2, Layout::kNHWC}}) {
    for (const int output_padding : {0, c.stride - 1}) {
      std::mt19937_64 rng(12);
      ConvTranspose2d layer("deconv", c.cin, c.cout, c.stride, output_padding);
      layer.weight().value = RandomMat(9 * c.cin, c.cout, &rng, 0.2f);
      layer.bias().value = RandomMat(1, c.cout, &rng);
      const ImageShape in{c.h, c.w, c.cin};
      const Mat x = RandomMat(3, in.size(), &rng);
      const Mat dy = RandomMat(3, layer.OutputShape(in).size(), &rng);
      const auto forward = [&](Mat* y) { layer.Forward(x, in, y); };
      const auto backward = [&](const Mat& g, Mat* dx) { layer.Backward(x, in, g, dx); };
      const Outputs fp = RunIn(&layer, Precision::kFp32, forward, backward, dy);
      const Outputs bf = RunIn(&layer, Precision::kBf16, forward, backward, dy);
      SCOPED_TRACE("stride " + std::to_string(c.stride) + ", output padding " + std::to_string(output_padding));
      ExpectClose(bf, fp, true);
    }
  }
}

TEST(Bf16LinearTest, StaysWithinTheBoundOfFloat32) {
  if (!bf16::Supported()) GTEST_SKIP() << "this CPU lacks AVX-512 BF16";
  std::mt19937_64 rng(13);
  Linear layer("fc", 70, 33);
  layer.weight().value = RandomMat(70, 33, &rng, 0.1f);
  layer.bias().value = RandomMat(1, 33, &rng);
  const Mat x = RandomMat(40, 70, &rng);
  const Mat dy = RandomMat(40, 33, &rng);
  const auto forward = [&](Mat* y) { layer.Forward(x, y); };
  const auto backward = [&](const Mat& g, Mat* dx) { layer.Backward(x, g, dx); };
  const Outputs fp = RunIn(&layer, Precision::kFp32, forward, backward, dy);
  const Outputs bf = RunIn(&layer, Precision::kBf16, forward, backward, dy);
  ExpectClose(bf, fp, true);
}

// Gradients accumulate across calls in bf16 as in float32 (the learner sums several losses).
TEST(Bf16LinearTest, WeightGradientsAccumulate) {
  if (!bf16::Supported()) GTEST_SKIP() << "this CPU lacks AVX-512 BF16";
  std::mt19937_64 rng(14);
  Linear layer("fc", 16, 8);
  layer.set_precision(Precision::kBf16);
  layer.weight().value = RandomMat(16, 8, &rng);
  const Mat x = RandomMat(32, 16, &rng), dy = RandomMat(32, 8, &rng);
  layer.Backward(x, dy, nullptr);
  const Mat once = layer.weight().grad;
  layer.Backward(x, dy, nullptr);
  EXPECT_LT(RelativeError(layer.weight().grad, 2 * once), 1e-6);
}

// Small batches (the actors' 8-14 UAVs) are bound by reading the weights: float32 there.
TEST(Bf16LinearTest, BatchesUnder32RowsComputeInFloat32) {
  std::mt19937_64 rng(15);
  Linear fp("fc", 16, 8), bf("fc", 16, 8);
  bf.set_precision(Precision::kBf16);
  fp.weight().value = bf.weight().value = RandomMat(16, 8, &rng);
  const Mat x = RandomMat(31, 16, &rng);
  Mat y_fp, y_bf;
  fp.Forward(x, &y_fp);
  bf.Forward(x, &y_bf);
  EXPECT_EQ(y_fp, y_bf);
}

TEST(ChoosePrecisionTest, Float32IsAlwaysGivenAndBf16WhereTheCpuHasIt) {
  EXPECT_EQ(ChoosePrecision(Precision::kFp32).precision, Precision::kFp32);
  EXPECT_TRUE(ChoosePrecision(Precision::kFp32).fallback.empty());
  const PrecisionChoice bf = ChoosePrecision(Precision::kBf16);
  EXPECT_EQ(bf.precision, bf16::Supported() ? Precision::kBf16 : Precision::kFp32);
  EXPECT_EQ(bf.fallback.empty(), bf16::Supported());
}

}  // namespace
}  // namespace cfsnav::nn
