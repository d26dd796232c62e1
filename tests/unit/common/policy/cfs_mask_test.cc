#include "common/policy/cfs_mask.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "common/nn/gradcheck.h"

namespace cfsnav::policy {
namespace {

CfsSpec Spec(float eps, int mlp_hidden, float init_weight, bool all_open_start = false,
             CfsGate gate = CfsGate::kPaper) {
  CfsSpec s;
  s.eps = eps;
  s.mlp_hidden = mlp_hidden;
  s.init_weight = init_weight;
  s.all_open_start = all_open_start;
  s.gate = gate;
  return s;
}

// Checks the mask's gradients for the loss sum(x' .* r) + its L0 penalty by finite differences
// (relative 3e-2, step 1e-3), the hard concrete's noise fixed: every evaluation draws from a
// generator seeded with gate_seed (none: the deterministic mask). Returns the cache of the
// analytic pass and dL/dx.
CfsMaskCache ExpectMaskGradientsMatch(CfsMask* mask, std::optional<uint64_t> gate_seed, nn::Mat* dx) {
  std::mt19937_64 rng(3);
  const nn::Mat x = nn::Mat::Random(4, mask->channels()), r = nn::Mat::Random(4, mask->channels());
  const auto forward = [&](CfsMaskCache* c) {
    std::mt19937_64 gate_rng(gate_seed.value_or(0));
    mask->ComputeMask(c, gate_seed ? &gate_rng : nullptr);
  };
  const auto loss = [&] {
    CfsMaskCache c;
    forward(&c);
    nn::Mat y;
    mask->Apply(c, x, &y);
    return (y.cast<double>().array() * r.cast<double>().array()).sum() + mask->SparsityPenalty(c);
  };
  nn::ZeroGrad(mask->Parameters());
  CfsMaskCache cache;
  forward(&cache);
  EXPECT_GT((cache.slope.array() > 0).count(), 2) << "channels where the gradient is";
  mask->Backward(cache, x, r, dx);
  for (nn::Parameter* p : mask->Parameters()) {
    const nn::Mat analytic = p->grad;
    const auto res = nn::CheckGradient(&p->value, analytic, loss, 1e-3, 60, &rng, 1e-2);
    EXPECT_LT(res.max_rel_error, 3e-2) << p->name << ": " << res.worst;
  }
  if (dx != nullptr) {
    EXPECT_LT((*dx - (r.array().rowwise() * nn::RowVec(cache.mask).array()).matrix()).cwiseAbs().maxCoeff(), 1e-6f);
  }
  return cache;
}

TEST(CfsMaskTest, MaskIsExactlyZeroWhereWHatIsZeroAndNearOneElsewhere) {
  std::mt19937_64 rng(1);
  const float eps = 1e-8f;
  CfsMask mask("cfs", 64, Spec(eps, 16, 1.0f));
  mask.Init(&rng);
  CfsMaskCache cache;
  mask.ComputeMask(&cache);
  int zeros = 0, ones = 0;
  for (int c = 0; c < 64; ++c) {
    const float w_hat = cache.gate(0, c), m = cache.mask(0, c);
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
      CfsMask drawn("cfs", 64, Spec(eps, 16, 1.0f)), open("cfs", 64, Spec(eps, 16, 1.0f, /*all_open_start=*/true));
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
        const float wh = b.gate(0, c);
        steep += 2 * wh * eps / ((wh * wh + eps) * (wh * wh + eps)) >= 0.99f * slope;
      }
      EXPECT_GE(steep, 64 * CfsMask::ZeroFraction(a) - 0.5f) << "every channel the default closed is steep here";
    }
  }
}

TEST(CfsMaskTest, ApplyScalesEachChannel) {
  std::mt19937_64 rng(2);
  CfsMask mask("cfs", 8, Spec(1e-8f, 4, 1.0f));
  mask.Init(&rng);
  CfsMaskCache cache;
  mask.ComputeMask(&cache);
  nn::Mat x = nn::Mat::Random(3, 8), y;
  mask.Apply(cache, x, &y);
  for (int c = 0; c < 8; ++c) EXPECT_FLOAT_EQ(y(1, c), x(1, c) * cache.mask(0, c));
}

// With a large eps the mask is a smooth function of w and the MLP (with the paper's 1e-8 it
// is flat almost everywhere, so nothing could be checked).
TEST(CfsMaskTest, GradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(3);
  CfsMask mask("cfs", 6, Spec(0.3f, 5, 0.7f));
  mask.Init(&rng);
  nn::Mat dx;
  ExpectMaskGradientsMatch(&mask, std::nullopt, &dx);
}

// The eps schedule: log-linear from eps_start to eps over eps_anneal_updates, eps after it and
// without a schedule; a mask follows SetUpdate.
TEST(CfsMaskTest, TheEpsScheduleFallsLogLinearlyToThePapersEps) {
  CfsSpec spec = Spec(1e-8f, 4, 1.0f);
  EXPECT_FLOAT_EQ(CfsEpsAt(spec, 0), 1e-8f);
  EXPECT_FLOAT_EQ(CfsEpsAt(spec, 1000000), 1e-8f);
  spec.eps_start = 1e-2f;
  spec.eps_anneal_updates = 1000;
  EXPECT_FLOAT_EQ(CfsEpsAt(spec, 0), 1e-2f);
  EXPECT_NEAR(CfsEpsAt(spec, 500), 1e-5f, 1e-10f);  // the geometric mean halfway
  EXPECT_FLOAT_EQ(CfsEpsAt(spec, 1000), 1e-8f);
  EXPECT_FLOAT_EQ(CfsEpsAt(spec, 5000), 1e-8f);
  std::mt19937_64 rng(5);
  CfsMask mask("cfs", 16, spec);
  mask.Init(&rng);
  CfsMaskCache early, late;
  mask.ComputeMask(&early);
  mask.SetUpdate(1000);
  mask.ComputeMask(&late);
  EXPECT_FLOAT_EQ(mask.eps(), 1e-8f);
  for (int c = 0; c < 16; ++c) {
    const float wh = early.gate(0, c);
    EXPECT_EQ(wh, late.gate(0, c));  // the weights did not change, only eps
    if (wh > 0) EXPECT_LT(early.mask(0, c), late.mask(0, c)) << c;
  }
}

// At an eps of the schedule the mask's gradients are those of m = w_hat^2 / (w_hat^2 + eps(u)).
TEST(CfsMaskTest, ScheduledEpsGradientsMatchFiniteDifferences) {
  CfsSpec spec = Spec(0.01f, 5, 0.7f);
  spec.eps_start = 1.0f;
  spec.eps_anneal_updates = 100;
  std::mt19937_64 rng(3);
  CfsMask mask("cfs", 6, spec);
  mask.Init(&rng);
  mask.SetUpdate(40);  // eps = 10^(-0.8) = 0.158
  EXPECT_NEAR(mask.eps(), std::pow(10.0f, -0.8f), 1e-5f);
  ExpectMaskGradientsMatch(&mask, std::nullopt, nullptr);
}

// Straight-through: the paper's mask forward, and backward the surrogate dm/dh = 1, so that
// dL/dh (the last bias's gradient, h = fc2(hidden) + bias) is dL/dm = sum over rows of
// dL/dx' * x, for closed channels too.
TEST(CfsMaskTest, StraightThroughPassesTheMasksGradientToEveryChannel) {
  std::mt19937_64 rng(1), same(1);
  CfsMask paper("cfs", 32, Spec(1e-8f, 8, 1.0f)),
      straight("cfs", 32, Spec(1e-8f, 8, 1.0f, false, CfsGate::kStraightThrough));
  paper.Init(&rng);
  straight.Init(&same);
  CfsMaskCache a, b;
  paper.ComputeMask(&a);
  straight.ComputeMask(&b);
  EXPECT_EQ(a.mask, b.mask);
  ASSERT_GT(CfsMask::ZeroFraction(b), 0.1f);  // some channels closed
  const nn::Mat x = nn::Mat::Random(5, 32), d_out = nn::Mat::Random(5, 32);
  nn::ZeroGrad(straight.Parameters());
  straight.Backward(b, x, d_out, nullptr);
  const nn::Mat d_mask = (d_out.array() * x.array()).colwise().sum();
  const nn::Parameter* bias = straight.Parameters().back();  // fc2's bias
  ASSERT_EQ(bias->grad.cols(), 32);
  EXPECT_LT((bias->grad - d_mask).cwiseAbs().maxCoeff(), 1e-5f);
  EXPECT_FLOAT_EQ(straight.Stats("x", b).grad_fraction, 1.0f);
  // The paper's gradient: none for the closed channels.
  nn::ZeroGrad(paper.Parameters());
  paper.Backward(a, x, d_out, nullptr);
  const nn::Parameter* paper_bias = paper.Parameters().back();
  for (int c = 0; c < 32; ++c) {
    if (a.mask(0, c) == 0) EXPECT_EQ(paper_bias->grad(0, c), 0.0f) << c;
  }
  EXPECT_LE(paper.Stats("x", a).grad_fraction, 1.0f - CfsMask::ZeroFraction(a) + 1e-6f);
}

// The hard concrete: deterministically clamp(sigmoid(log alpha) * 1.2 - 0.1, 0, 1); with noise
// a draw inside [0, 1] that is exactly 0 or 1 for some channels; the L0 penalty is
// l0_weight * mean P(m > 0).
TEST(CfsMaskTest, HardConcreteGateAndItsPenalty) {
  CfsSpec spec = Spec(1e-8f, 8, 1.0f, false, CfsGate::kHardConcrete);
  spec.l0_weight = 0.5f;
  std::mt19937_64 rng(2);
  CfsMask mask("cfs", 64, spec);
  mask.Init(&rng);
  CfsMaskCache fixed, noisy;
  mask.ComputeMask(&fixed);
  std::mt19937_64 gate_rng(9);
  mask.ComputeMask(&noisy, &gate_rng);
  double open = 0;
  int exact = 0;
  for (int c = 0; c < 64; ++c) {
    const double h = fixed.h(0, c), s = 1.0 / (1.0 + std::exp(-h));
    EXPECT_NEAR(fixed.mask(0, c), std::clamp(s * 1.2 - 0.1, 0.0, 1.0), 1e-6) << c;
    EXPECT_EQ(fixed.gate(0, c), fixed.h(0, c));
    EXPECT_GE(noisy.mask(0, c), 0.0f);
    EXPECT_LE(noisy.mask(0, c), 1.0f);
    exact += noisy.mask(0, c) == 0.0f || noisy.mask(0, c) == 1.0f;
    open += 1.0 / (1.0 + std::exp(-(h - (2.0 / 3.0) * std::log(0.1 / 1.1))));
  }
  EXPECT_GT(exact, 0);
  EXPECT_NEAR(mask.SparsityPenalty(fixed), 0.5 * open / 64, 1e-5);
  spec.l0_weight = 0;
  CfsMask free("cfs", 64, spec);
  EXPECT_EQ(free.SparsityPenalty(fixed), 0.0f);
}

// The hard concrete's gradients, noise fixed (the same draws for every evaluation) and the L0
// penalty in the loss.
TEST(CfsMaskTest, HardConcreteGradientsMatchFiniteDifferences) {
  CfsSpec spec = Spec(1e-8f, 5, 0.7f, false, CfsGate::kHardConcrete);
  spec.l0_weight = 0.3f;
  std::mt19937_64 rng(3);
  CfsMask mask("cfs", 6, spec);
  mask.Init(&rng);
  ExpectMaskGradientsMatch(&mask, 17, nullptr);
}

// The L0 schedule: the penalty's weight rises linearly from 0 to l0_weight over
// l0_anneal_updates, l0_weight after it and without a schedule; the penalty and its gradient
// follow SetUpdate.
TEST(CfsMaskTest, TheL0ScheduleRaisesThePenaltyLinearly) {
  CfsSpec spec = Spec(1e-8f, 4, 1.0f, false, CfsGate::kHardConcrete);
  spec.l0_weight = 3.0f;
  EXPECT_FLOAT_EQ(CfsL0WeightAt(spec, 0), 3.0f);
  spec.l0_anneal_updates = 1000;
  EXPECT_FLOAT_EQ(CfsL0WeightAt(spec, 0), 0.0f);
  EXPECT_FLOAT_EQ(CfsL0WeightAt(spec, 250), 0.75f);
  EXPECT_FLOAT_EQ(CfsL0WeightAt(spec, 1000), 3.0f);
  EXPECT_FLOAT_EQ(CfsL0WeightAt(spec, 5000), 3.0f);
  std::mt19937_64 rng(6);
  CfsMask mask("cfs", 16, spec);
  mask.Init(&rng);
  CfsMaskCache cache;
  mask.ComputeMask(&cache);
  EXPECT_EQ(mask.SparsityPenalty(cache), 0.0f);
  mask.SetUpdate(250);
  const Scalar quarter = mask.SparsityPenalty(cache);
  mask.SetUpdate(1000);
  EXPECT_GT(quarter, 0.0f);
  EXPECT_NEAR(mask.SparsityPenalty(cache), 4 * quarter, 1e-5f);
  mask.SetUpdate(400);
  ExpectMaskGradientsMatch(&mask, 17, nullptr);  // the penalty's gradient at the schedule's weight
}

// All open for the hard concrete: every deterministic mask exactly 1.
TEST(CfsMaskTest, AnAllOpenStartOpensEveryHardConcreteChannel) {
  std::mt19937_64 rng(4);
  CfsMask mask("cfs", 64, Spec(1e-8f, 16, 1.0f, true, CfsGate::kHardConcrete));
  mask.Init(&rng);
  CfsMaskCache cache;
  mask.ComputeMask(&cache);
  EXPECT_EQ(cache.mask.minCoeff(), 1.0f);
  EXPECT_GE(cache.h.minCoeff(), 3.0f - 1e-5f);
}

// The diagnostics: quantiles of w_hat, and channels opened and closed against Init's mask.
TEST(CfsMaskTest, StatsCountChannelsOpenedAndClosedSinceInit) {
  std::mt19937_64 rng(6);
  CfsMask mask("cfs", 32, Spec(1e-8f, 8, 1.0f));
  mask.Init(&rng);
  CfsMaskCache cache;
  mask.ComputeMask(&cache);
  CfsMaskStats s = mask.Stats("latent", cache);
  EXPECT_STREQ(s.name, "latent");
  EXPECT_EQ(s.opened, 0);
  EXPECT_EQ(s.closed, 0);
  EXPECT_EQ(s.grad_fraction, 0.0f);  // no Backward yet
  EXPECT_LE(s.gate_p10, s.gate_p50);
  EXPECT_LE(s.gate_p50, s.gate_p90);
  EXPECT_GE(s.gate_p10, 0.0f);  // w_hat is a ReLU
  // Shift the last bias: closed channels open, open ones close.
  int was_closed = 0, was_open = 0;
  nn::Parameter* bias = mask.Parameters().back();
  for (int c = 0; c < 32; ++c) {
    if (cache.mask(0, c) == 0 && was_closed < 3) {
      bias->value(0, c) += 10.0f;
      ++was_closed;
    } else if (cache.mask(0, c) > 0 && was_open < 2) {
      bias->value(0, c) -= 10.0f;
      ++was_open;
    }
  }
  ASSERT_EQ(was_closed, 3);
  ASSERT_EQ(was_open, 2);
  mask.ComputeMask(&cache);
  s = mask.Stats("latent", cache);
  EXPECT_EQ(s.opened, 3);
  EXPECT_EQ(s.closed, 2);
}

}  // namespace
}  // namespace cfsnav::policy
