#include "common/policy/cfs_mask.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/nn/gradcheck.h"

namespace cfsnav::policy {
namespace {

TEST(CfsMaskTest, MaskIsExactlyZeroWhereWHatIsZeroAndNearOneElsewhere) {
  std::mt19937_64 rng(1);
  const float eps = 1e-8f;
  CfsMask mask("cfs", 64, 16, eps, 1.0f);
  mask.Init(&rng);
  CfsMaskCache cache;
  mask.ComputeMask(&cache);
  int zeros = 0, ones = 0;
  for (int c = 0; c < 64; ++c) {
    const float w_hat = cache.w_hat(0, c), m = cache.mask(0, c);
    if (w_hat == 0.0f) {
      EXPECT_EQ(m, 0.0f) << c;
      ++zeros;
    } else {
      // m = 1 - eps / (w_hat^2 + eps): within eps / w_hat^2 of 1 (so within eps where
      // w_hat >= 1), plus float rounding.
      EXPECT_NEAR(m, 1.0f, 1.01f * eps / (w_hat * w_hat) + 1e-6f) << c << " w_hat " << w_hat;
      ++ones;
    }
  }
  // With orthogonal MLP weights on w = 1, ReLU leaves a real mix of both.
  EXPECT_GT(zeros, 0);
  EXPECT_GT(ones, 0);
  EXPECT_FLOAT_EQ(CfsMask::ZeroFraction(cache), static_cast<float>(zeros) / 64.0f);
}

// The all-open start: every channel open (m >= 100/101) and on the steep part of the mask,
// where the default initialisation closes about half of them (no gradient there).
TEST(CfsMaskTest, AnAllOpenStartOpensEveryChannelWithAGradientToLearnFrom) {
  for (const float eps : {1e-8f, 1e-2f}) {
    for (uint64_t seed : {1, 2, 3}) {
      std::mt19937_64 rng(seed), same(seed);
      CfsMask drawn("cfs", 64, 16, eps, 1.0f), open("cfs", 64, 16, eps, 1.0f, /*all_open_start=*/true);
      drawn.Init(&rng);
      open.Init(&same);
      CfsMaskCache a, b;
      drawn.ComputeMask(&a);
      open.ComputeMask(&b);
      EXPECT_GT(CfsMask::ZeroFraction(a), 0.2f) << seed;
      EXPECT_EQ(CfsMask::ZeroFraction(b), 0.0f) << seed;
      EXPECT_GE(b.mask.minCoeff(), 100.0f / 101.0f - 1e-4f) << "eps " << eps << " seed " << seed;
      // dm/dw_hat = 2 w_hat eps / (w_hat^2 + eps)^2, at least its value at w_hat = 10 sqrt(eps)
      // for the channels raised to the margin: not the flat tail of an almost-one mask.
      const float w = 10.0f * std::sqrt(eps);
      const float slope = 2 * w * eps / ((w * w + eps) * (w * w + eps));
      int steep = 0;
      for (int c = 0; c < 64; ++c) {
        const float wh = b.w_hat(0, c);
        steep += 2 * wh * eps / ((wh * wh + eps) * (wh * wh + eps)) >= 0.99f * slope;
      }
      EXPECT_GE(steep, 64 * CfsMask::ZeroFraction(a) - 0.5f) << "every channel the default closed is steep here";
    }
  }
}

TEST(CfsMaskTest, ApplyScalesEachChannel) {
  std::mt19937_64 rng(2);
  CfsMask mask("cfs", 8, 4, 1e-8f, 1.0f);
  mask.Init(&rng);
  CfsMaskCache cache;
  mask.ComputeMask(&cache);
  nn::Mat x = nn::Mat::Random(3, 8), y;
  mask.Apply(cache, x, &y);
  for (int c = 0; c < 8; ++c) EXPECT_FLOAT_EQ(y(1, c), x(1, c) * cache.mask(0, c));
}

// With a large eps the mask is a smooth function of w and the MLP (with the paper's 1e-8 it
// is flat almost everywhere, so nothing could be checked). Tolerance: relative 3e-2, step 1e-3.
TEST(CfsMaskTest, GradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(3);
  CfsMask mask("cfs", 6, 5, 0.3f, 0.7f);
  mask.Init(&rng);
  const nn::Mat x = nn::Mat::Random(4, 6), r = nn::Mat::Random(4, 6);
  const auto loss = [&] {
    CfsMaskCache c;
    mask.ComputeMask(&c);
    nn::Mat y;
    mask.Apply(c, x, &y);
    return (y.cast<double>().array() * r.cast<double>().array()).sum();
  };
  nn::ZeroGrad(mask.Parameters());
  CfsMaskCache cache;
  mask.ComputeMask(&cache);
  nn::Mat dx;
  mask.Backward(cache, x, r, &dx);
  for (nn::Parameter* p : mask.Parameters()) {
    const nn::Mat analytic = p->grad;
    const auto res = nn::CheckGradient(&p->value, analytic, loss, 1e-3, 60, &rng, 1e-2);
    EXPECT_LT(res.max_rel_error, 3e-2) << p->name << ": " << res.worst;
  }
  EXPECT_LT((dx - (r.array().rowwise() * nn::RowVec(cache.mask).array()).matrix()).cwiseAbs().maxCoeff(), 1e-6f);
}

}  // namespace
}  // namespace cfsnav::policy
