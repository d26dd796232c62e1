#include "common/nn/layer_norm.h"

#include <gtest/gtest.h>

#include "common/nn/activations.h"
#include "layer_test_util.h"

namespace cfsnav::nn {
namespace {

using testing::Probe;
using testing::RandomMat;

TEST(LayerNormTest, NormalisesEachRow) {
  std::mt19937_64 rng(9);
  LayerNorm ln("ln", 16);
  const Mat x = RandomMat(3, 16, &rng, 4.0f).array() + 2.0f;
  Mat y;
  LayerNormCache cache;
  ln.Forward(x, &y, &cache);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(y.row(i).mean(), 0.0f, 1e-5f);
    EXPECT_NEAR((y.row(i).array().square()).mean(), 1.0f, 1e-3f);
  }
}

// Tolerance: relative 2e-2, step 1e-2 (float32; LayerNorm is smooth but not linear).
TEST(LayerNormTest, GradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(10);
  LayerNorm ln("ln", 6);
  ln.Parameters()[0]->value = RandomMat(1, 6, &rng).array() + 1.0f;
  ln.Parameters()[1]->value = RandomMat(1, 6, &rng);
  Mat x = RandomMat(3, 6, &rng);
  const Mat r = RandomMat(3, 6, &rng);
  const auto loss = [&] {
    Mat y;
    LayerNormCache c;
    ln.Forward(x, &y, &c);
    return Probe(y, r);
  };
  Mat y, dx;
  LayerNormCache cache;
  ln.Forward(x, &y, &cache);
  ZeroGrad(ln.Parameters());
  ln.Backward(cache, r, &dx);
  const Mat dg = ln.Parameters()[0]->grad, db = ln.Parameters()[1]->grad;
  EXPECT_LT(CheckGradient(&ln.Parameters()[0]->value, dg, loss, 1e-2, 100, &rng).max_rel_error, 2e-2);
  EXPECT_LT(CheckGradient(&ln.Parameters()[1]->value, db, loss, 1e-2, 100, &rng).max_rel_error, 2e-2);
  EXPECT_LT(CheckGradient(&x, dx, loss, 1e-2, 100, &rng).max_rel_error, 2e-2);
}

// Tolerance: relative 1e-2, step 1e-3; inputs kept away from the ReLU kink.
TEST(ActivationsTest, ReluAndTanhGradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(11);
  Mat x = RandomMat(4, 5, &rng);
  x = (x.array().abs() < 0.05f).select(0.3f, x.array());
  const Mat r = RandomMat(4, 5, &rng);
  for (const bool relu : {true, false}) {
    const auto f = [&](Mat v) {
      if (relu) {
        ReluInPlace(&v);
      } else {
        TanhInPlace(&v);
      }
      return v;
    };
    const Mat y = f(x);
    Mat dx = r;
    if (relu) {
      ReluBackwardInPlace(y, &dx);
    } else {
      TanhBackwardInPlace(y, &dx);
    }
    EXPECT_LT(CheckGradient(
                  &x, dx, [&] { return Probe(f(x), r); }, 1e-3, 100, &rng)
                  .max_rel_error,
              1e-2)
        << (relu ? "relu" : "tanh");
  }
}

}  // namespace
}  // namespace cfsnav::nn
