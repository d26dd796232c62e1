#include "common/nn/conv_transpose2d.h"

#include <gtest/gtest.h>

#include "layer_test_util.h"

namespace cfsnav::nn {
namespace {

using testing::Probe;
using testing::RandomMat;

// torch's ConvTranspose2d, written out: y[s*p + k] += x[p] * W_k, plus bias.
Mat NaiveConvTranspose(const Mat& x, ImageShape in, const Mat& w, const Mat& b, int stride, int pad) {
  const int oh = (in.h - 1) * stride + 3 + pad, ow = (in.w - 1) * stride + 3 + pad, co = static_cast<int>(w.cols());
  Mat y(x.rows(), oh * ow * co);
  for (Eigen::Index n = 0; n < x.rows(); ++n) {
    for (int p = 0; p < oh * ow; ++p) y.row(n).segment(p * co, co) = b;
    for (int iy = 0; iy < in.h; ++iy) {
      for (int ix = 0; ix < in.w; ++ix) {
        for (int k = 0; k < 9; ++k) {
          const int yy = iy * stride + k / 3, xx = ix * stride + k % 3;
          for (int c = 0; c < in.c; ++c) {
            for (int o = 0; o < co; ++o) {
              y(n, (yy * ow + xx) * co + o) += x(n, (iy * in.w + ix) * in.c + c) * w(k * in.c + c, o);
            }
          }
        }
      }
    }
  }
  return y;
}

struct Case {
  int h, w, cin, cout, stride, output_padding;
};

class ConvTranspose2dTest : public ::testing::TestWithParam<Case> {};

TEST_P(ConvTranspose2dTest, ForwardMatchesTheDirectDefinition) {
  const Case c = GetParam();
  std::mt19937_64 rng(4);
  ConvTranspose2d layer("deconv", c.cin, c.cout, c.stride, c.output_padding);
  layer.weight().value = RandomMat(9 * c.cin, c.cout, &rng);
  layer.bias().value = RandomMat(1, c.cout, &rng);
  const ImageShape in{c.h, c.w, c.cin};
  const Mat x = RandomMat(2, in.size(), &rng);
  Mat y;
  layer.Forward(x, in, &y);
  const Mat expected = NaiveConvTranspose(x, in, layer.weight().value, layer.bias().value, c.stride, c.output_padding);
  ASSERT_EQ(y.cols(), expected.cols());
  EXPECT_LT((y - expected).cwiseAbs().maxCoeff(), 1e-4f * (1.0f + expected.cwiseAbs().maxCoeff()));
}

// Tolerance: relative 2e-2, step 1e-2, float32 central differences of a linear probe loss.
TEST_P(ConvTranspose2dTest, GradientsMatchFiniteDifferences) {
  const Case c = GetParam();
  std::mt19937_64 rng(5);
  ConvTranspose2d layer("deconv", c.cin, c.cout, c.stride, c.output_padding);
  layer.weight().value = RandomMat(9 * c.cin, c.cout, &rng, 0.5f);
  layer.bias().value = RandomMat(1, c.cout, &rng);
  const ImageShape in{c.h, c.w, c.cin};
  Mat x = RandomMat(2, in.size(), &rng);
  const Mat r = RandomMat(2, layer.OutputShape(in).size(), &rng);
  const auto loss = [&] {
    Mat y;
    layer.Forward(x, in, &y);
    return Probe(y, r);
  };
  ZeroGrad(layer.Parameters());
  Mat dx;
  layer.Backward(x, in, r, &dx);
  const Mat dw = layer.weight().grad, db = layer.bias().grad;
  EXPECT_LT(CheckGradient(&layer.weight().value, dw, loss, 1e-2, 200, &rng).max_rel_error, 2e-2);
  EXPECT_LT(CheckGradient(&layer.bias().value, db, loss, 1e-2, 200, &rng).max_rel_error, 2e-2);
  EXPECT_LT(CheckGradient(&x, dx, loss, 1e-2, 200, &rng).max_rel_error, 2e-2);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ConvTranspose2dTest,
                         ::testing::Values(Case{4, 5, 5, 4, 1, 0}, Case{5, 5, 3, 2, 2, 1}, Case{4, 3, 4, 3, 2, 0},
                                           Case{3, 3, 2, 2, 3, 2}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           const Case& c = info.param;
                           return std::to_string(c.h) + "x" + std::to_string(c.w) + "_" + std::to_string(c.cin) + "to" +
                                  std::to_string(c.cout) + "_stride" + std::to_string(c.stride) + "_outpad" +
                                  std::to_string(c.output_padding);
                         });

}  // namespace
}  // namespace cfsnav::nn
