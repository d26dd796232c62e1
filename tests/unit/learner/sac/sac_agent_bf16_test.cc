// sac.precision BF16: a whole update against the float32 one on the same batch, and the
// fallback where the CPU lacks bf16. The second runs for real in sac_bf16_fallback_test, the
// same file under DNNL_MAX_CPU_ISA=AVX512_CORE (oneDNN then reports no bf16 on any CPU).
#include <gtest/gtest.h>

#include "learner/sac/sac_agent.h"
#include "tests/support/random_batch.h"

namespace cfsnav::learner::sac {
namespace {

policy::PolicySpec Spec() {
  policy::PolicySpec s;
  s.observation = {.frames = 3, .height = 32, .width = 32, .depth_bits = 8};
  s.num_filters = 8;
  s.latent_dim = 16;
  s.hidden_dim = 64;
  s.cfs.mlp_hidden = 8;
  return s;
}

SacOptions Options(nn::Precision p) {
  // Every part of the update on each call: actor and targets too.
  return SacOptions{.actor_update_every = 1, .target_update_every = 1, .precision = p};
}

std::vector<float> Values(SacAgent* agent) {
  checkpoint::Payload state;
  agent->SaveState(&state);
  std::vector<float> out;
  for (const auto& t : state.parameters()) out.insert(out.end(), t.values().begin(), t.values().end());
  return out;
}

// Every trained network's parameters: trunk, critic, actor, decoder.
nn::ParameterList TrainedParameters(SacAgent* agent) {
  nn::ParameterList out;
  for (const nn::ParameterList& list : {agent->trunk().Parameters(), agent->critic().Parameters(),
                                        agent->actor().Parameters(), agent->decoder().Parameters()}) {
    out.insert(out.end(), list.begin(), list.end());
  }
  return out;
}

// Their gradients, concatenated.
Eigen::VectorXd Gradients(SacAgent* agent) {
  std::vector<double> out;
  for (const nn::Parameter* p : TrainedParameters(agent)) {
    out.insert(out.end(), p->grad.data(), p->grad.data() + p->grad.size());
  }
  return Eigen::Map<Eigen::VectorXd>(out.data(), static_cast<Eigen::Index>(out.size()));
}

double RelativeError(const Eigen::VectorXd& got, const Eigen::VectorXd& want) {
  return (got - want).norm() / want.norm();
}

// Each loss's gradient (all networks, one vector) and value on `agent`.
struct LossGradients {
  double critic, actor, reconstruction;
  Eigen::VectorXd d_critic, d_actor, d_reconstruction;
};

LossGradients Losses(SacAgent* agent, const Batch& batch, const nn::Mat& noise) {
  const auto zero = [&] { nn::ZeroGrad(TrainedParameters(agent)); };
  LossGradients out;
  double q_mean = 0, log_pi = 0;
  zero();
  out.critic = agent->CriticLossAndGrad(batch, agent->TargetQ(batch, noise), &q_mean);
  out.d_critic = Gradients(agent);
  SharedEncoding enc;
  agent->Encode(batch.frames, &enc);
  std::vector<policy::CfsMaskStats> masks;
  zero();
  out.actor = agent->ActorLossAndGrad(enc, batch, noise, &log_pi, &masks);
  out.d_actor = Gradients(agent);
  zero();
  out.reconstruction = agent->ReconstructionLossAndGrad(enc, batch);
  out.d_reconstruction = Gradients(agent);
  return out;
}

// Tolerance, on the same batch and weights: each loss within 1 % of float32's, and each loss's
// gradient no further from float32's than twice as far as float32's own gradient moves when
// every weight is perturbed by 0.2 % (relative, rms; bf16 rounds a weight by up to 0.4 %).
// That yardstick, not a fixed bound, because at initialisation these gradients are mostly
// cancellation: the perturbation alone moves the encoder's RAE gradient by 12 %, and bf16
// by as much (measured: bf16 / yardstick 1.3 critic, 0.08 actor, 0.96 RAE; losses within 1e-3).
TEST(SacAgentBf16Test, AWholeUpdateStaysWithinTheToleranceOfFloat32) {
  if (!nn::bf16::Supported()) GTEST_SKIP() << "this CPU lacks AVX-512 BF16";
  const Batch batch = testing::RandomBatch(Spec(), 32, 3);
  SacAgent fp(Spec(), Options(nn::Precision::kFp32), 7), bf(Spec(), Options(nn::Precision::kBf16), 7),
      perturbed(Spec(), Options(nn::Precision::kFp32), 7);
  ASSERT_EQ(bf.precision().precision, nn::Precision::kBf16);
  std::mt19937_64 rng(8);
  std::normal_distribution<float> normal;
  for (nn::Parameter* p : TrainedParameters(&perturbed)) {
    for (Eigen::Index i = 0; i < p->value.size(); ++i) p->value.data()[i] *= 1.0f + 0.002f * normal(rng);
  }
  nn::Mat noise(32, policy::kActionDim);
  for (Eigen::Index i = 0; i < noise.size(); ++i) noise.data()[i] = normal(rng);
  const LossGradients f = Losses(&fp, batch, noise), b = Losses(&bf, batch, noise),
                      y = Losses(&perturbed, batch, noise);
  const auto expect_close = [](double got, double want, const char* what) {
    EXPECT_NEAR(got, want, 1e-2 * std::abs(want)) << what;
  };
  const auto expect_gradient_close = [](const Eigen::VectorXd& got, const Eigen::VectorXd& want,
                                        const Eigen::VectorXd& yardstick, const char* what) {
    const double error = RelativeError(got, want), allowed = 2 * RelativeError(yardstick, want);
    EXPECT_LT(error, allowed) << what;
    EXPECT_GT(error, 0) << what << ": exactly the float32 gradient, bf16 did not run";
  };
  expect_close(b.critic, f.critic, "critic");
  expect_close(b.actor, f.actor, "actor");
  expect_close(b.reconstruction, f.reconstruction, "reconstruction");
  expect_gradient_close(b.d_critic, f.d_critic, y.d_critic, "critic");
  expect_gradient_close(b.d_actor, f.d_actor, y.d_actor, "actor");
  expect_gradient_close(b.d_reconstruction, f.d_reconstruction, y.d_reconstruction, "reconstruction");
  // The whole update, from the same weights: its losses as above.
  const UpdateMetrics fu = fp.Update(batch), bu = bf.Update(batch);
  expect_close(bu.critic_loss, fu.critic_loss, "update: critic");
  expect_close(bu.actor_loss, fu.actor_loss, "update: actor");
  expect_close(bu.reconstruction_loss, fu.reconstruction_loss, "update: reconstruction");
}

TEST(SacAgentBf16Test, WithoutBf16TheCpuFallsBackToExactlyFloat32) {
  if (nn::bf16::Supported()) GTEST_SKIP() << "this CPU has bf16: sac_bf16_fallback_test caps it away";
  const Batch batch = testing::RandomBatch(Spec(), 16, 4);
  SacAgent fp(Spec(), Options(nn::Precision::kFp32), 7), asked(Spec(), Options(nn::Precision::kBf16), 7);
  EXPECT_EQ(asked.precision().precision, nn::Precision::kFp32);
  EXPECT_NE(asked.precision().fallback.find("AVX-512 BF16"), std::string::npos) << asked.precision().fallback;
  EXPECT_TRUE(fp.precision().fallback.empty());
  for (int i = 0; i < 2; ++i) {
    const UpdateMetrics f = fp.Update(batch), a = asked.Update(batch);
    EXPECT_EQ(f.critic_loss, a.critic_loss) << i;
    EXPECT_EQ(f.actor_loss, a.actor_loss) << i;
  }
  EXPECT_EQ(Values(&fp), Values(&asked));
}

}  // namespace
}  // namespace cfsnav::learner::sac
