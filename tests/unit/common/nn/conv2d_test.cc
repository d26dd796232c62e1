#include "common/nn/conv2d.h"

#include <gtest/gtest.h>

#include "common/nn/init.h"
#include "layer_test_util.h"

namespace cfsnav::nn {
namespace {

using testing::Probe;
using testing::RandomMat;

// Direct definition of the layer, for checking Forward: NHWC or NCHW input, 3x3, valid.
Mat NaiveConv(const Mat& x, ImageShape in, Layout layout, const Mat& w, const Mat& b, int stride) {
  const int oh = (in.h - 3) / stride + 1, ow = (in.w - 3) / stride + 1, co = static_cast<int>(w.cols());
  Mat y(x.rows(), oh * ow * co);
  for (Eigen::Index n = 0; n < x.rows(); ++n) {
    for (int oy = 0; oy < oh; ++oy) {
      for (int ox = 0; ox < ow; ++ox) {
        for (int o = 0; o < co; ++o) {
          double acc = b(0, o);
          for (int kh = 0; kh < 3; ++kh) {
            for (int kw = 0; kw < 3; ++kw) {
              for (int c = 0; c < in.c; ++c) {
                const int yy = oy * stride + kh, xx = ox * stride + kw;
                const float v =
                    layout == Layout::kNHWC ? x(n, (yy * in.w + xx) * in.c + c) : x(n, (c * in.h + yy) * in.w + xx);
                acc += static_cast<double>(v) * w((kh * 3 + kw) * in.c + c, o);
              }
            }
          }
          y(n, (oy * ow + ox) * co + o) = static_cast<float>(acc);
        }
      }
    }
  }
  return y;
}

struct ConvCase {
  int h, w, cin, cout, stride;
  Layout layout;
};

class Conv2dTest : public ::testing::TestWithParam<ConvCase> {};

TEST_P(Conv2dTest, ForwardMatchesTheDirectDefinition) {
  const ConvCase c = GetParam();
  std::mt19937_64 rng(1);
  Conv2d conv("conv", c.cin, c.cout, c.stride, c.layout);
  conv.weight().value = RandomMat(9 * c.cin, c.cout, &rng);
  conv.bias().value = RandomMat(1, c.cout, &rng);
  const ImageShape in{c.h, c.w, c.cin};
  const Mat x = RandomMat(3, in.size(), &rng);
  Mat y;
  conv.Forward(x, in, &y);
  const Mat expected = NaiveConv(x, in, c.layout, conv.weight().value, conv.bias().value, c.stride);
  ASSERT_EQ(y.cols(), conv.OutputShape(in).size());
  EXPECT_LT((y - expected).cwiseAbs().maxCoeff(), 1e-4f * (1.0f + expected.cwiseAbs().maxCoeff()));
}

// Tolerance: relative error 2e-2 with step 1e-2 in float32 (central differences; the probe
// loss is linear in each parameter, so only rounding limits agreement).
TEST_P(Conv2dTest, GradientsMatchFiniteDifferences) {
  const ConvCase c = GetParam();
  std::mt19937_64 rng(2);
  Conv2d conv("conv", c.cin, c.cout, c.stride, c.layout);
  conv.weight().value = RandomMat(9 * c.cin, c.cout, &rng, 0.5f);
  conv.bias().value = RandomMat(1, c.cout, &rng);
  const ImageShape in{c.h, c.w, c.cin};
  Mat x = RandomMat(2, in.size(), &rng);
  const Mat r = RandomMat(2, conv.OutputShape(in).size(), &rng);
  const auto loss = [&] {
    Mat y;
    conv.Forward(x, in, &y);
    return Probe(y, r);
  };
  ZeroGrad(conv.Parameters());
  Mat dx;
  const bool want_dx = c.layout == Layout::kNHWC;
  conv.Backward(x, in, r, want_dx ? &dx : nullptr);
  const Mat dw = conv.weight().grad, db = conv.bias().grad;
  EXPECT_LT(CheckGradient(&conv.weight().value, dw, loss, 1e-2, 200, &rng).max_rel_error, 2e-2);
  EXPECT_LT(CheckGradient(&conv.bias().value, db, loss, 1e-2, 200, &rng).max_rel_error, 2e-2);
  if (want_dx) {
    EXPECT_LT(CheckGradient(&x, dx, loss, 1e-2, 200, &rng).max_rel_error, 2e-2);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, Conv2dTest,
    ::testing::Values(ConvCase{7, 6, 5, 4, 1, Layout::kNHWC}, ConvCase{9, 9, 3, 8, 2, Layout::kNHWC},
                      ConvCase{10, 8, 2, 3, 2, Layout::kNHWC}, ConvCase{9, 11, 3, 4, 2, Layout::kNCHW},
                      ConvCase{6, 7, 2, 3, 1, Layout::kNCHW}, ConvCase{8, 8, 4, 4, 3, Layout::kNHWC}),
    [](const ::testing::TestParamInfo<ConvCase>& info) {
      const ConvCase& c = info.param;
      return std::to_string(c.h) + "x" + std::to_string(c.w) + "_" + std::to_string(c.cin) + "to" +
             std::to_string(c.cout) + "_stride" + std::to_string(c.stride) +
             (c.layout == Layout::kNHWC ? "_NHWC" : "_NCHW");
    });

TEST(Conv2dInitTest, DeltaOrthogonalHasOnlyAnOrthogonalCentreTap) {
  std::mt19937_64 rng(3);
  Conv2d conv("conv", 8, 8, 1);
  InitDeltaOrthogonal(&conv.weight(), &conv.bias(), 8, &rng);
  const Mat centre = conv.weight().value.middleRows(4 * 8, 8);
  EXPECT_LT((centre.transpose() * centre - 2.0f * Mat::Identity(8, 8)).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_FLOAT_EQ(conv.weight().value.squaredNorm(), centre.squaredNorm());
  EXPECT_FLOAT_EQ(conv.bias().value.squaredNorm(), 0.0f);
}

}  // namespace
}  // namespace cfsnav::nn
