#include "common/policy/policy.h"

#include <gtest/gtest.h>

namespace cfsnav::policy {
namespace {

PolicySpec Spec(bool cfs) {
  PolicySpec s;
  s.observation = {.frames = 2, .height = 20, .width = 20, .depth_bits = 8};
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
  nn::Mat f(n, static_cast<Eigen::Index>(s.observation.StackValues()));
  for (Eigen::Index i = 0; i < f.size(); ++i) f.data()[i] = u(rng);
  return f;
}

TEST(PolicyTest, SerialisationRoundTripsToIdenticalActions) {
  Policy a(Spec(true)), b(Spec(true));
  a.Init(1);
  b.Init(2);
  std::vector<float> flat;
  nn::FlattenValues(a.Parameters(), &flat);
  ASSERT_TRUE(b.LoadFlat(flat, a.fingerprint(), 0).ok());
  const nn::Mat frames = Frames(3, a.spec(), 3), vec = nn::Mat::Random(3, kVectorObsDim);
  nn::Mat act_a, act_b;
  a.Act(frames, vec, true, nullptr, &act_a);
  b.Act(frames, vec, true, nullptr, &act_b);
  EXPECT_EQ(act_a, act_b);
}

// An eps schedule of the masks follows the learner step the weights came with: the same
// weights act differently at the schedule's start and end, and alike at the same step.
TEST(PolicyTest, TheMasksEpsFollowsTheLearnerStepOfTheWeights) {
  PolicySpec spec = Spec(true);
  spec.cfs.eps_start = 0.9f;
  spec.cfs.eps_anneal_updates = 100;
  Policy a(spec), b(spec);
  a.Init(1);
  std::vector<float> flat;
  nn::FlattenValues(a.Parameters(), &flat);
  const nn::Mat frames = Frames(3, spec, 3), vec = nn::Mat::Random(3, kVectorObsDim);
  nn::Mat start, end, same;
  ASSERT_TRUE(a.LoadFlat(flat, a.fingerprint(), 0).ok());
  a.Act(frames, vec, true, nullptr, &start);
  ASSERT_TRUE(a.LoadFlat(flat, a.fingerprint(), 100).ok());
  a.Act(frames, vec, true, nullptr, &end);
  ASSERT_TRUE(b.LoadFlat(flat, a.fingerprint(), 100).ok());
  b.Act(frames, vec, true, nullptr, &same);
  EXPECT_NE(start, end);
  EXPECT_EQ(end, same);
}

TEST(PolicyTest, WeightsOfAnotherArchitectureAreRefused) {
  Policy cfs(Spec(true)), plain(Spec(false));
  cfs.Init(1);
  plain.Init(1);
  EXPECT_NE(cfs.fingerprint(), plain.fingerprint());
  std::vector<float> flat;
  nn::FlattenValues(cfs.Parameters(), &flat);
  const Status s = plain.LoadFlat(flat, cfs.fingerprint(), 0);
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

// The swarm's observations as the simulator lays them out (UAV after UAV, row-major) give the
// actions Act() gives on the matrices, UAV after UAV.
TEST(PolicyTest, ActingOnASwarmIsActingOnItsRows) {
  Policy p(Spec(true));
  p.Init(6);
  const int uavs = 5;
  const nn::Mat frames = Frames(uavs, p.spec(), 7), vec = nn::Mat::Random(uavs, kVectorObsDim);
  std::vector<float> flat_frames, flat_vec;
  for (int i = 0; i < uavs; ++i) {
    for (Eigen::Index j = 0; j < frames.cols(); ++j) flat_frames.push_back(static_cast<float>(frames(i, j)));
    for (Eigen::Index j = 0; j < vec.cols(); ++j) flat_vec.push_back(static_cast<float>(vec(i, j)));
  }
  for (const bool deterministic : {true, false}) {
    std::mt19937_64 r1(3), r2(3);
    nn::Mat expected;
    p.Act(frames, vec, deterministic, &r1, &expected);
    std::vector<float> actions;
    p.ActOnSwarm(flat_frames, flat_vec, uavs, deterministic, &r2, &actions);
    ASSERT_EQ(actions.size(), static_cast<std::size_t>(uavs * kActionDim));
    for (int i = 0; i < uavs; ++i) {
      for (int k = 0; k < kActionDim; ++k) EXPECT_EQ(actions[i * kActionDim + k], expected(i, k)) << i << "," << k;
    }
  }
}

}  // namespace
}  // namespace cfsnav::policy
