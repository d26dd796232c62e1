#include "common/policy/policy.h"

#include <gtest/gtest.h>

namespace cfsnav::policy {
namespace {

PolicySpec Spec(bool cfs) {
  PolicySpec s;
  s.frames = 2;
  s.height = s.width = 20;
  s.num_filters = 4;
  s.latent_dim = 6;
  s.hidden_dim = 16;
  s.cfs.enabled = cfs;
  s.cfs.mlp_hidden = 8;
  return s;
}

nn::Mat Frames(int n, const PolicySpec& s, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  nn::Mat f(n, s.frames * s.height * s.width);
  for (Eigen::Index i = 0; i < f.size(); ++i) f.data()[i] = u(rng);
  return f;
}

TEST(PolicyTest, SerialisationRoundTripsToIdenticalActions) {
  Policy a(Spec(true)), b(Spec(true));
  a.Init(1);
  b.Init(2);
  std::vector<float> flat;
  nn::FlattenValues(a.Parameters(), &flat);
  ASSERT_TRUE(b.LoadFlat(flat, a.fingerprint()).ok());
  const nn::Mat frames = Frames(3, a.spec(), 3), vec = nn::Mat::Random(3, kVectorObsDim);
  nn::Mat act_a, act_b;
  a.Act(frames, vec, true, nullptr, &act_a);
  b.Act(frames, vec, true, nullptr, &act_b);
  EXPECT_EQ(act_a, act_b);
}

TEST(PolicyTest, WeightsOfAnotherArchitectureAreRefused) {
  Policy cfs(Spec(true)), plain(Spec(false));
  cfs.Init(1);
  plain.Init(1);
  EXPECT_NE(cfs.fingerprint(), plain.fingerprint());
  std::vector<float> flat;
  nn::FlattenValues(cfs.Parameters(), &flat);
  const Status s = plain.LoadFlat(flat, cfs.fingerprint());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("fingerprint"), std::string::npos);
}

TEST(PolicyTest, SampledActionsAreBoundedAndSeeded) {
  Policy p(Spec(true));
  p.Init(4);
  const nn::Mat frames = Frames(8, p.spec(), 5), vec = nn::Mat::Random(8, kVectorObsDim);
  std::mt19937_64 r1(9), r2(9);
  nn::Mat a1, a2;
  p.Act(frames, vec, false, &r1, &a1);
  p.Act(frames, vec, false, &r2, &a2);
  EXPECT_EQ(a1, a2);
  EXPECT_EQ(a1.cols(), kActionDim);
  EXPECT_LE(a1.cwiseAbs().maxCoeff(), 1.0f);
}

}  // namespace
}  // namespace cfsnav::policy
