#include "common/nn/linear.h"

#include <gtest/gtest.h>

#include "common/nn/init.h"
#include "layer_test_util.h"

namespace cfsnav::nn {
namespace {

using testing::Probe;
using testing::RandomMat;

TEST(LinearTest, ForwardIsXTimesWPlusB) {
  Linear fc("fc", 2, 3);
  fc.weight().value << 1, 2, 3, 4, 5, 6;
  fc.bias().value << 0.5f, -1, 0;
  Mat x(1, 2);
  x << 1, -1;
  Mat y;
  fc.Forward(x, &y);
  EXPECT_FLOAT_EQ(y(0, 0), 1 - 4 + 0.5f);
  EXPECT_FLOAT_EQ(y(0, 1), 2 - 5 - 1);
  EXPECT_FLOAT_EQ(y(0, 2), 3 - 6);
}

// Tolerance: relative 1e-2, step 1e-2 (float32, linear probe loss).
TEST(LinearTest, GradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(6);
  Linear fc("fc", 7, 5);
  InitOrthogonal(&fc.weight(), &fc.bias(), &rng);
  fc.bias().value = RandomMat(1, 5, &rng);
  Mat x = RandomMat(4, 7, &rng);
  const Mat r = RandomMat(4, 5, &rng);
  const auto loss = [&] {
    Mat y;
    fc.Forward(x, &y);
    return Probe(y, r);
  };
  ZeroGrad(fc.Parameters());
  Mat dx;
  fc.Backward(x, r, &dx);
  const Mat dw = fc.weight().grad, db = fc.bias().grad;
  EXPECT_LT(CheckGradient(&fc.weight().value, dw, loss, 1e-2, 100, &rng).max_rel_error, 1e-2);
  EXPECT_LT(CheckGradient(&fc.bias().value, db, loss, 1e-2, 100, &rng).max_rel_error, 1e-2);
  EXPECT_LT(CheckGradient(&x, dx, loss, 1e-2, 100, &rng).max_rel_error, 1e-2);
}

TEST(LinearTest, BackwardAccumulatesUntilZeroed) {
  std::mt19937_64 rng(7);
  Linear fc("fc", 3, 2);
  const Mat x = RandomMat(2, 3, &rng), dy = RandomMat(2, 2, &rng);
  ZeroGrad(fc.Parameters());
  fc.Backward(x, dy, nullptr);
  const Mat once = fc.weight().grad;
  fc.Backward(x, dy, nullptr);
  EXPECT_LT((fc.weight().grad - 2 * once).cwiseAbs().maxCoeff(), 1e-6f);
  ZeroGrad(fc.Parameters());
  EXPECT_FLOAT_EQ(fc.weight().grad.squaredNorm(), 0.0f);
}

TEST(InitTest, OrthogonalHasOrthonormalColumnsOrRows) {
  std::mt19937_64 rng(8);
  const Mat tall = Orthogonal(12, 5, 1.0f, &rng);
  EXPECT_LT((tall.transpose() * tall - Mat::Identity(5, 5)).cwiseAbs().maxCoeff(), 1e-5f);
  const Mat wide = Orthogonal(4, 9, 2.0f, &rng);
  EXPECT_LT((wide * wide.transpose() - 4.0f * Mat::Identity(4, 4)).cwiseAbs().maxCoeff(), 1e-5f);
}

}  // namespace
}  // namespace cfsnav::nn
