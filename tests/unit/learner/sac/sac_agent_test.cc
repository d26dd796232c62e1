#include "learner/sac/sac_agent.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "common/nn/gradcheck.h"
#include "tests/support/random_batch.h"

namespace cfsnav::learner::sac {
namespace {

policy::PolicySpec SmallSpec() {
  policy::PolicySpec s;
  s.observation = {.frames = 2, .height = 20, .width = 20, .depth_bits = 8};  // 20 -> 9 -> 7 -> 5 -> 3
  s.num_filters = 8;
  s.latent_dim = 5;
  s.hidden_dim = 12;
  s.cfs.mlp_hidden = 4;
  s.cfs.eps = 0.2f;  // smooth masks, so that their gradients are checkable
  // Keeps pi out of tanh saturation, where log(1 - tanh^2) cancels catastrophically in float32.
  s.log_std_max = 0.0f;
  return s;
}

using cfsnav::testing::RandomBatch;

nn::Mat Noise(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> d(0.0f, 1.0f);
  nn::Mat m(n, policy::kActionDim);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = d(rng);
  return m;
}

// Checks every parameter tensor's analytic gradient (already in .grad) against the directional
// finite difference of loss() along a random unit direction over that tensor.
void ExpectGradientsMatch(const nn::ParameterList& params, const std::function<double()>& loss, double tolerance,
                          const char* what) {
  std::mt19937_64 rng(99);
  std::vector<nn::Mat> analytic;
  for (nn::Parameter* p : params) analytic.push_back(p->grad);
  for (std::size_t i = 0; i < params.size(); ++i) {
    ASSERT_GT(analytic[i].cwiseAbs().maxCoeff(), 0.0) << what << " " << params[i]->name << ": no gradient at all";
    const auto r = nn::CheckDirectionalGradient(&params[i]->value, analytic[i], loss, 1e-6, &rng);
    EXPECT_LT(r.rel_error(), tolerance) << what << " " << params[i]->name << ": analytic " << r.analytic << ", numeric "
                                        << r.numeric;
  }
}

// Moves every parameter off SAC-AE's initial values: delta-orthogonal kernels with zero bias put
// whole borders of pre-activations exactly on the ReLU kink, where no finite difference agrees
// with a one-sided derivative.
void Jitter(const nn::ParameterList& params, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> d(0.0, 0.05);
  for (nn::Parameter* p : params) {
    for (Eigen::Index i = 0; i < p->value.size(); ++i) p->value.data()[i] += d(rng);
  }
}

using nn::Concat;

// Tolerance below: relative 1e-3 between the analytic and numeric directional derivatives,
// step 1e-6 along a unit direction, in double precision (the _f64 build of the same sources).
// Measured agreement: 1.4e-4 at worst; with a step of 1e-4 a ReLU kink among thousands of
// pre-activations is sometimes crossed (0.5 % errors). A wrong gradient is off by O(1).
TEST(SacAgentTest, CriticLossGradientsMatchFiniteDifferences) {
  const auto spec = SmallSpec();
  SacAgent agent(spec, SacOptions{}, 1);
  Jitter(Concat(agent.trunk().Parameters(), agent.critic().Parameters()), 21);
  const Batch b = RandomBatch(spec, 4, 2);
  const nn::Mat target = agent.TargetQ(b, Noise(4, 3));
  agent.CriticLossAndGrad(b, target, nullptr);
  const auto params = Concat(agent.trunk().Parameters(), agent.critic().Parameters());
  // loss() re-zeroes the gradients; ExpectGradientsMatch copied them first.
  ExpectGradientsMatch(
      params, [&] { return agent.CriticLossAndGrad(b, target, nullptr); }, 1e-3, "critic");
}

// The Huber TD loss: delta at the median |TD error| of the batch, so that both of its pieces
// (quadratic within delta, linear beyond) are checked.
TEST(SacAgentTest, HuberCriticLossGradientsMatchFiniteDifferences) {
  const auto spec = SmallSpec();
  const Batch b = RandomBatch(spec, 8, 2);
  const auto jittered = [&](const SacOptions& options) {
    auto agent = std::make_unique<SacAgent>(spec, options, 1);
    Jitter(Concat(agent->trunk().Parameters(), agent->critic().Parameters()), 21);
    return agent;
  };
  auto mse = jittered(SacOptions{});
  const nn::Mat target = mse->TargetQ(b, Noise(8, 3));
  SharedEncoding enc;
  mse->Encode(b.frames, &enc);
  CriticActivations q;
  mse->critic().ForwardQ(enc.head.latent, b.vec, b.action, &q);
  std::vector<double> errors;
  for (const nn::Mat* qi : {&q.q1(), &q.q2()}) {
    for (Eigen::Index i = 0; i < qi->rows(); ++i) errors.push_back(std::abs(double((*qi)(i, 0) - target(i, 0))));
  }
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  const auto delta = static_cast<float>(errors[errors.size() / 2]);
  ASSERT_GT(delta, 0.0f);
  auto huber = jittered(SacOptions{.huber_critic_loss = true, .huber_delta = delta});
  const double huber_loss = huber->CriticLossAndGrad(b, target, nullptr);
  EXPECT_LT(huber_loss, mse->CriticLossAndGrad(b, target, nullptr));  // linear beyond delta: below the square
  const auto params = Concat(huber->trunk().Parameters(), huber->critic().Parameters());
  ExpectGradientsMatch(
      params, [&] { return huber->CriticLossAndGrad(b, target, nullptr); }, 1e-3, "huber critic");
}

// Within delta the Huber loss is the MSE, value and gradient.
TEST(SacAgentTest, HuberCriticLossIsTheMseWithinDelta) {
  const auto spec = SmallSpec();
  const Batch b = RandomBatch(spec, 4, 2);
  SacAgent mse(spec, SacOptions{}, 1), huber(spec, SacOptions{.huber_critic_loss = true, .huber_delta = 1e6f}, 1);
  const nn::Mat target = mse.TargetQ(b, Noise(4, 3));
  EXPECT_DOUBLE_EQ(huber.CriticLossAndGrad(b, target, nullptr), mse.CriticLossAndGrad(b, target, nullptr));
  const auto pm = Concat(mse.trunk().Parameters(), mse.critic().Parameters());
  const auto ph = Concat(huber.trunk().Parameters(), huber.critic().Parameters());
  for (std::size_t i = 0; i < pm.size(); ++i) EXPECT_EQ(pm[i]->grad, ph[i]->grad) << pm[i]->name;
}

// The clip scales the critic optimiser's whole gradient (conv trunk and critic) to the norm
// asked for, keeping its direction; without a clip, or under it, nothing changes.
TEST(SacAgentTest, CriticGradientClipScalesTheGlobalNormDown) {
  const auto spec = SmallSpec();
  const Batch b = RandomBatch(spec, 4, 2);
  SacAgent free(spec, SacOptions{}, 1);
  const nn::Mat target = free.TargetQ(b, Noise(4, 3));
  free.CriticLossAndGrad(b, target, nullptr);
  const auto free_params = Concat(free.trunk().Parameters(), free.critic().Parameters());
  const double norm = nn::GradNorm(free_params);
  ASSERT_GT(norm, 0.0);
  EXPECT_DOUBLE_EQ(free.ClipCriticGradient(), norm);
  EXPECT_DOUBLE_EQ(nn::GradNorm(free_params), norm);  // clip 0: untouched

  SacAgent above(spec, SacOptions{.critic_grad_clip_norm = static_cast<float>(2 * norm)}, 1);
  above.CriticLossAndGrad(b, target, nullptr);
  EXPECT_DOUBLE_EQ(above.ClipCriticGradient(), norm);
  const auto above_params = Concat(above.trunk().Parameters(), above.critic().Parameters());
  for (std::size_t i = 0; i < free_params.size(); ++i) EXPECT_EQ(above_params[i]->grad, free_params[i]->grad);

  SacAgent clipped(spec, SacOptions{.critic_grad_clip_norm = static_cast<float>(norm / 4)}, 1);
  clipped.CriticLossAndGrad(b, target, nullptr);
  EXPECT_DOUBLE_EQ(clipped.ClipCriticGradient(), norm);
  const auto params = Concat(clipped.trunk().Parameters(), clipped.critic().Parameters());
  EXPECT_NEAR(nn::GradNorm(params), norm / 4, 1e-5 * norm);
  for (std::size_t i = 0; i < params.size(); ++i) {
    EXPECT_LT((params[i]->grad - free_params[i]->grad / 4).norm(), 1e-5 * norm) << params[i]->name;
  }
}

// The paper's mask, the same at an eps of a schedule, and the hard-concrete gate with its L0
// penalty in the loss and its noise fixed (a generator seeded alike for every evaluation).
TEST(SacAgentTest, ActorLossWithCfsGradientsMatchFiniteDifferences) {
  enum Variant { kPaper, kScheduledEps, kHardConcrete };
  for (const Variant variant : {kPaper, kScheduledEps, kHardConcrete}) {
    auto spec = SmallSpec();
    spec.cfs.on_actor_input = spec.cfs.on_hidden2 = true;
    if (variant == kScheduledEps) {
      spec.cfs.eps_start = 1.0f;
      spec.cfs.eps_anneal_updates = 10;
    }
    if (variant == kHardConcrete) {
      spec.cfs.gate = policy::CfsGate::kHardConcrete;
      spec.cfs.l0_weight = 0.1f;
    }
    SacAgent agent(spec, SacOptions{}, 4);
    agent.actor().SetUpdate(3);  // eps 10^(-0.3 * 0.7) with the schedule
    Jitter(agent.actor().Parameters(), 22);
    const Batch b = RandomBatch(spec, 4, 5);
    const nn::Mat noise = Noise(4, 6);
    SharedEncoding enc;
    agent.Encode(b.frames, &enc);
    const auto loss = [&] {
      double unused = 0;
      std::mt19937_64 gate_rng(8);
      return agent.ActorLossAndGrad(enc, b, noise, &unused, nullptr, nullptr,
                                    variant == kHardConcrete ? &gate_rng : nullptr);
    };
    loss();
    ExpectGradientsMatch(agent.actor().Parameters(), loss, 1e-3,
                         variant == kPaper          ? "actor"
                         : variant == kScheduledEps ? "actor, eps scheduled"
                                                    : "actor, hard concrete");
  }
}

// The actor's diagnostics are what its activations say: a mean action per dimension inside
// [-1, 1], the saturated share a fraction, the log-std inside its bounds; and what the last
// actor update saw is carried on the next updates' metrics.
TEST(SacAgentTest, ActorDiagnosticsDescribeTheGaussianOnTheBatch) {
  const auto spec = SmallSpec();
  SacAgent agent(spec, SacOptions{}, 4);
  const Batch b = RandomBatch(spec, 4, 5);
  SharedEncoding enc;
  agent.Encode(b.frames, &enc);
  double log_pi = 0;
  ActorDiagnostics d;
  agent.ActorLossAndGrad(enc, b, Noise(4, 6), &log_pi, nullptr, &d);
  ASSERT_EQ(d.mean_action.size(), 3u);
  for (double a : d.mean_action) {
    EXPECT_GE(a, -1);
    EXPECT_LE(a, 1);
  }
  EXPECT_GE(d.saturated_fraction, 0);
  EXPECT_LE(d.saturated_fraction, 1);
  EXPECT_GE(d.log_std_mean, spec.log_std_min);
  EXPECT_LE(d.log_std_mean, spec.log_std_max);
  const UpdateMetrics first = agent.Update(b), second = agent.Update(b);  // actor every 2nd update
  EXPECT_EQ(first.actor.mean_action.size(), 3u);
  EXPECT_EQ(second.actor.mean_action, first.actor.mean_action);
}

TEST(SacAgentTest, TemperatureGradientMatchesFiniteDifferences) {
  const auto spec = SmallSpec();
  SacAgent agent(spec, SacOptions{.init_temperature = 0.3f}, 7);
  const double log_pi_mean = -1.7;
  agent.TemperatureLossAndGrad(log_pi_mean);
  const nn::Mat analytic = agent.log_alpha().grad;
  std::mt19937_64 rng(1);
  const auto res = nn::CheckGradient(
      &agent.log_alpha().value, analytic, [&] { return agent.TemperatureLossAndGrad(log_pi_mean); }, 1e-3, 1, &rng);
  EXPECT_LT(res.max_rel_error, 1e-3) << res.worst;
}

TEST(SacAgentTest, ReconstructionLossGradientsMatchFiniteDifferences) {
  const auto spec = SmallSpec();
  SacAgent agent(spec, SacOptions{.decoder_latent_lambda = 0.1f}, 8);
  Jitter(Concat(Concat(agent.trunk().Parameters(), agent.critic().head().Parameters()), agent.decoder().Parameters()),
         23);
  const Batch b = RandomBatch(spec, 3, 9);
  const auto loss = [&] {
    SharedEncoding enc;
    agent.Encode(b.frames, &enc);
    return agent.ReconstructionLossAndGrad(enc, b);
  };
  loss();
  const auto params =
      Concat(Concat(agent.trunk().Parameters(), agent.critic().head().Parameters()), agent.decoder().Parameters());
  ExpectGradientsMatch(params, loss, 1e-3, "rae");
}

TEST(SacAgentTest, FusedCriticAndReconstructionGradientsMatchFiniteDifferences) {
  const auto spec = SmallSpec();
  SacAgent agent(spec, SacOptions{.decoder_latent_lambda = 0.1f, .fused_encoder_update = true}, 13);
  Jitter(Concat(Concat(agent.trunk().Parameters(), agent.critic().Parameters()), agent.decoder().Parameters()), 24);
  const Batch b = RandomBatch(spec, 3, 14);
  const nn::Mat target = agent.TargetQ(b, Noise(3, 15));
  const auto loss = [&] {
    SharedEncoding enc;
    agent.Encode(b.frames, &enc);
    const auto [critic, rae] = agent.CriticAndReconstructionLossAndGrad(enc, b, target, nullptr);
    return critic + rae;
  };
  loss();
  const auto params =
      Concat(Concat(agent.trunk().Parameters(), agent.critic().Parameters()), agent.decoder().Parameters());
  ExpectGradientsMatch(params, loss, 1e-3, "fused");
}

TEST(SacAgentTest, ReconstructionTargetQuantisesLikeSacAe) {
  auto spec = SmallSpec();
  SacAgent agent(spec, SacOptions{}, 10);
  nn::Mat frames = nn::Mat::Zero(1, static_cast<Eigen::Index>(spec.observation.StackValues()));
  frames(0, 0) = 1.0f;  // byte 255 -> 31 / 32 - 0.5
  frames(0, static_cast<Eigen::Index>(spec.observation.Pixels())) =
      8.0f / 255.0f;  // frame 1, pixel 0: byte 8 -> 1 / 32 - 0.5
  const nn::Mat t = agent.ReconstructionTarget(frames);
  EXPECT_FLOAT_EQ(t(0, 0), 31.0f / 32.0f - 0.5f);
  EXPECT_FLOAT_EQ(t(0, 1), 1.0f / 32.0f - 0.5f);  // NHWC: pixel 0, channel 1
  EXPECT_FLOAT_EQ(t(0, 2), -0.5f);
}

class SacAgentUpdateTest : public ::testing::TestWithParam<bool> {};

TEST_P(SacAgentUpdateTest, UpdateIsDeterministicForASeedAndReportsMetrics) {
  const auto spec = SmallSpec();
  const Batch b = RandomBatch(spec, 8, 11);
  const SacOptions options{.fused_encoder_update = GetParam()};
  SacAgent a(spec, options, 12), c(spec, options, 12);
  UpdateMetrics ma, mc;
  for (int i = 0; i < 3; ++i) {
    ma = a.Update(b);
    mc = c.Update(b);
  }
  EXPECT_EQ(ma.critic_loss, mc.critic_loss);
  EXPECT_EQ(ma.reconstruction_loss, mc.reconstruction_loss);
  EXPECT_EQ(a.updates(), 3);
  EXPECT_TRUE(ma.actor_updated);       // updates 0 and 2 are actor steps (actor_update_every 2)
  EXPECT_EQ(ma.cfs_masks.size(), 2u);  // latent and hidden1 by default
  EXPECT_TRUE(std::isfinite(ma.actor_loss) && std::isfinite(ma.alpha) && std::isfinite(ma.q_mean));
  EXPECT_GT(ma.critic_grad_norm, 0.0);
  EXPECT_GT(ma.reconstruction_loss, 0.0);
}

TEST(LearningRateScaleTest, ConstantWithoutDecayElseLinearDownToTheFinalFraction) {
  SacOptions o;
  EXPECT_EQ(LearningRateScale(o, 0), 1.0);
  EXPECT_EQ(LearningRateScale(o, 1000000), 1.0);
  o.lr_decay_updates = 100;
  o.final_lr_fraction = 0.2f;
  EXPECT_EQ(LearningRateScale(o, 0), 1.0);
  EXPECT_NEAR(LearningRateScale(o, 50), 0.6, 1e-7);
  EXPECT_NEAR(LearningRateScale(o, 100), 0.2, 1e-7);
  EXPECT_NEAR(LearningRateScale(o, 5000), 0.2, 1e-7);
}

// Adam's step is linear in its rate: from the same state, batch and noise, the critic's step
// at half the rate moves every Q-network parameter half as far, in the same direction.
TEST(SacAgentLearningRateTest, TheScheduleScalesTheOptimisersSteps) {
  const auto spec = SmallSpec();
  const Batch batch = RandomBatch(spec, 8, 11);
  const SacOptions constant{.fused_encoder_update = true};
  SacOptions decayed = constant;
  decayed.lr_decay_updates = 1;
  decayed.final_lr_fraction = 0.5f;
  SacAgent a(spec, constant, 12), b(spec, decayed, 12);
  EXPECT_EQ(a.Update(batch).lr_scale, 1.0);
  EXPECT_EQ(b.Update(batch).lr_scale, 1.0);  // update 0: the configured rates
  std::vector<nn::Mat> before;
  for (const nn::Parameter* p : a.critic().Parameters()) before.push_back(p->value);
  EXPECT_EQ(a.Update(batch).lr_scale, 1.0);
  EXPECT_NEAR(b.Update(batch).lr_scale, 0.5, 1e-7);
  const nn::ParameterList pa = a.critic().Parameters(), pb = b.critic().Parameters();
  for (std::size_t i = 0; i < before.size(); ++i) {
    const nn::Mat full = pa[i]->value - before[i], half = pb[i]->value - before[i];
    ASSERT_GT(full.norm(), 0.0f) << pa[i]->name;
    EXPECT_LT((half - 0.5f * full).norm(), 1e-3f * full.norm()) << pa[i]->name;
  }
}

INSTANTIATE_TEST_SUITE_P(ExactAndFused, SacAgentUpdateTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return std::string(info.param ? "Fused" : "Exact");
                         });

}  // namespace
}  // namespace cfsnav::learner::sac
