#include "common/policy/gaussian_actor.h"

#include <gtest/gtest.h>

#include "common/nn/gradcheck.h"

namespace cfsnav::policy {
namespace {

PolicySpec SmallSpec(bool cfs) {
  PolicySpec s;
  s.latent_dim = 5;
  s.hidden_dim = 12;
  s.cfs.enabled = cfs;
  s.cfs.eps = 0.2f;  // smooth enough to check; the paper's 1e-8 makes the mask flat
  s.cfs.mlp_hidden = 4;
  s.cfs.on_visual_latent = s.cfs.on_actor_input = s.cfs.on_hidden1 = s.cfs.on_hidden2 = true;
  // Keeps pi out of tanh saturation, where log(1 - tanh^2) cancels catastrophically in float32.
  s.log_std_max = 0.0f;
  return s;
}

nn::Mat Normal(int r, int c, std::mt19937_64* rng) {
  std::normal_distribution<float> d(0.0f, 1.0f);
  nn::Mat m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = d(*rng);
  return m;
}

// The whole squashed-Gaussian actor with CFS masks at all four positions: the loss
// sum(R .* tanh(pi)) + sum(r .* log_pi) with fixed noise (reparameterisation).
// Tolerance: relative 1e-5 between the analytic and numeric directional derivatives per tensor,
// step 1e-4 along a unit direction, in double precision (this test links the _f64 build).
TEST(ActorTest, SquashedGaussianLossGradientsMatchFiniteDifferences) {
  for (const bool cfs : {true, false}) {
    std::mt19937_64 rng(4);
    const PolicySpec spec = SmallSpec(cfs);
    GaussianActor actor(spec, 10);
    actor.Init(&rng);
    const nn::Mat features = Normal(3, 10, &rng), vec = Normal(3, kVectorObsDim, &rng);
    const nn::Mat noise = Normal(3, kActionDim, &rng);
    const nn::Mat r_pi = Normal(3, kActionDim, &rng), r_logpi = Normal(3, 1, &rng);
    const auto loss = [&] {
      GaussianActorActivations a;
      actor.Forward(features, vec, &noise, &a);
      return (a.pi_tanh.cast<double>().array() * r_pi.cast<double>().array()).sum() +
             (a.log_pi.cast<double>().array() * r_logpi.cast<double>().array()).sum();
    };
    GaussianActorActivations acts;
    actor.Forward(features, vec, &noise, &acts);
    nn::ZeroGrad(actor.Parameters());
    actor.Backward(features, vec, acts, r_pi, r_logpi);
    for (nn::Parameter* p : actor.Parameters()) {
      const nn::Mat analytic = p->grad;
      const auto r = nn::CheckDirectionalGradient(&p->value, analytic, loss, 1e-4, &rng);
      EXPECT_LT(r.rel_error(), 1e-5) << (cfs ? "cfs " : "no-cfs ") << p->name << ": analytic " << r.analytic
                                     << ", numeric " << r.numeric;
    }
  }
}

TEST(ActorTest, ActionsAreBoundedAndLogStdStaysInRange) {
  std::mt19937_64 rng(5);
  PolicySpec spec = SmallSpec(true);
  GaussianActor actor(spec, 10);
  actor.Init(&rng);
  const nn::Mat features = 50.0f * Normal(64, 10, &rng), vec = Normal(64, kVectorObsDim, &rng);
  const nn::Mat noise = Normal(64, kActionDim, &rng);
  GaussianActorActivations a;
  actor.Forward(features, vec, &noise, &a);
  EXPECT_LE(a.pi_tanh.cwiseAbs().maxCoeff(), 1.0f);
  EXPECT_GE(a.log_std.minCoeff(), spec.log_std_min);
  EXPECT_LE(a.log_std.maxCoeff(), spec.log_std_max);
  EXPECT_TRUE(a.log_pi.allFinite());
  GaussianActorActivations det;
  actor.Forward(features, vec, nullptr, &det);
  EXPECT_EQ(det.pi_tanh, a.mean_tanh);
}

TEST(ActorTest, CfsOffHasNoMaskParametersAndTheSameTrunk) {
  std::mt19937_64 rng(6);
  GaussianActor with(SmallSpec(true), 10), without(SmallSpec(false), 10);
  EXPECT_GT(with.Parameters().size(), without.Parameters().size());
  for (nn::Parameter* p : without.Parameters()) EXPECT_EQ(p->name.find("cfs"), std::string::npos) << p->name;
  GaussianActorActivations a;
  without.Init(&rng);
  without.Forward(Normal(2, 10, &rng), Normal(2, kVectorObsDim, &rng), nullptr, &a);
  EXPECT_TRUE(without.MaskStats(a).empty());
}

}  // namespace
}  // namespace cfsnav::policy
