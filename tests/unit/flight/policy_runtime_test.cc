// The policy as the library flies it: cfsnav's own policy on depth in metres, so it computes
// exactly what evaluation computes; a batch is the UAVs one by one; bad input is refused with
// the input, the UAV and the element named, never turned into a NaN command.
#include "flight/policy_runtime.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/obs/observation_spec.h"
#include "tests/support/initialised_policy.h"

namespace cfsnav::flight {
namespace {

using testing::InitialisedPolicy;
using testing::RandomObservations;
using testing::RepoConfig;

std::unique_ptr<PolicyRuntime> QuickStart() {
  auto r = PolicyRuntime::Create(InitialisedPolicy(RepoConfig("quickstart.pbtxt"), 3));
  EXPECT_TRUE(r.ok()) << r.status().message();
  return *std::move(r);
}

TEST(PolicyRuntimeTest, ComputesWhatTheSimulatorsPolicyComputes) {
  const config::Config config = RepoConfig("quickstart.pbtxt");
  auto runtime = QuickStart();
  const testing::Observations o = RandomObservations(config, 4, 9);
  std::vector<float> command(12);
  ASSERT_TRUE(runtime->Act(4, o.depth, o.goal, o.velocity, command).ok());

  // The evaluation's path: normalised frames and [goal, velocity] through Policy::ActOnSwarm.
  const obs::CameraModel camera = obs::CameraModel::FromConfig(config.camera());
  std::vector<float> frames, vec;
  for (float d : o.depth) frames.push_back(camera.Normalise(d));
  for (int u = 0; u < 4; ++u) {
    for (int k = 0; k < 3; ++k) vec.push_back(o.goal[u * 3 + k]);
    for (int k = 0; k < 3; ++k) vec.push_back(o.velocity[u * 3 + k]);
  }
  std::vector<float> actions;
  runtime->policy().ActOnSwarm(frames, vec, 4, true, nullptr, &actions);
  const obs::UavLimits limits = obs::UavLimits::FromConfig(config.uav());
  for (int u = 0; u < 4; ++u) {
    const Eigen::Vector3d c = obs::CommandFromAction(limits, {actions[u * 3], actions[u * 3 + 1], actions[u * 3 + 2]});
    for (int k = 0; k < 3; ++k) EXPECT_EQ(command[u * 3 + k], static_cast<float>(c[k])) << u << " " << k;
  }
}

TEST(PolicyRuntimeTest, ABatchIsItsUavsOneByOne) {
  auto runtime = QuickStart();
  const int uavs = 14;
  const testing::Observations o = RandomObservations(RepoConfig("quickstart.pbtxt"), uavs, 5);
  std::vector<float> batch(3 * uavs);
  ASSERT_TRUE(runtime->Act(uavs, o.depth, o.goal, o.velocity, batch).ok());
  const std::size_t per = static_cast<std::size_t>(runtime->depth_size());
  for (int u = 0; u < uavs; ++u) {
    std::vector<float> one(3);
    ASSERT_TRUE(runtime
                    ->Act(1, std::span(o.depth).subspan(u * per, per), std::span(o.goal).subspan(u * 3, 3),
                          std::span(o.velocity).subspan(u * 3, 3), one)
                    .ok());
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(one[k], batch[u * 3 + k], 1e-6) << u;
  }
}

TEST(PolicyRuntimeTest, ANonFiniteInputIsAnErrorNamingItNeverANanCommand) {
  auto runtime = QuickStart();
  testing::Observations o = RandomObservations(RepoConfig("quickstart.pbtxt"), 2, 1);
  std::vector<float> command(6, 7.0f);
  o.velocity[4] = std::nanf("");
  Status s = runtime->Act(2, o.depth, o.goal, o.velocity, command);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("velocity of UAV 1, element 1"), std::string::npos) << s.message();
  for (float c : command) EXPECT_EQ(c, 7.0f);  // untouched
  o.velocity[4] = 0;
  o.depth[runtime->depth_size() + 17] = INFINITY;
  s = runtime->Act(2, o.depth, o.goal, o.velocity, command);
  EXPECT_NE(s.message().find("depth of UAV 1, element 17"), std::string::npos) << s.message();
}

TEST(PolicyRuntimeTest, SizesThatDoNotMatchTheUavsAreRefused) {
  auto runtime = QuickStart();
  const testing::Observations o = RandomObservations(RepoConfig("quickstart.pbtxt"), 2, 1);
  std::vector<float> command(6);
  const Status s = runtime->Act(3, o.depth, o.goal, o.velocity, command);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("depth holds"), std::string::npos) << s.message();
  EXPECT_EQ(runtime->Act(0, o.depth, o.goal, o.velocity, command).code(), StatusCode::kInvalidArgument);
}

TEST(PolicyRuntimeTest, ACallersCameraThatDiffersIsNamed) {
  auto runtime = QuickStart();
  ObservationShape want = runtime->shape();
  EXPECT_TRUE(runtime->CheckShape(want).ok());
  want.width = 84;
  Status s = runtime->CheckShape(want);
  EXPECT_NE(s.message().find("width is 84"), std::string::npos) << s.message();
  want = runtime->shape();
  want.max_range = 10;
  s = runtime->CheckShape(want);
  EXPECT_NE(s.message().find("max_range is 10"), std::string::npos) << s.message();
}

TEST(PolicyRuntimeTest, APolicyThatDoesNotFitItsConfigIsRefused) {
  checkpoint::CheckpointPolicy p = InitialisedPolicy(RepoConfig("quickstart.pbtxt"), 3);
  p.config.mutable_network()->set_hidden_dim(128);
  const auto r = PolicyRuntime::Create(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("does not fit its config"), std::string::npos) << r.status().message();
}

TEST(PolicyRuntimeTest, AConfigOutOfRangeIsRefusedBeforeANetworkIsBuilt) {
  checkpoint::CheckpointPolicy p = InitialisedPolicy(RepoConfig("quickstart.pbtxt"), 3);
  p.config.mutable_network()->set_hidden_dim(1 << 30);
  const auto r = PolicyRuntime::Create(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("hidden_dim"), std::string::npos) << r.status().message();
}

TEST(PolicyRuntimeTest, Bf16InferenceStaysNearFloat32WhereTheCpuHasIt) {
  auto runtime = QuickStart();
  const testing::Observations o = RandomObservations(RepoConfig("quickstart.pbtxt"), 8, 2);
  std::vector<float> fp32(24), bf16(24);
  ASSERT_TRUE(runtime->Act(8, o.depth, o.goal, o.velocity, fp32).ok());
  const nn::PrecisionChoice choice = runtime->SetPrecision(nn::Precision::kBf16);
  ASSERT_TRUE(runtime->Act(8, o.depth, o.goal, o.velocity, bf16).ok());
  if (choice.precision != nn::Precision::kBf16) GTEST_SKIP() << "no native bf16 here: " << choice.fallback;
  for (int k = 0; k < 24; ++k) EXPECT_NEAR(bf16[k], fp32[k], 0.05) << k;
}

}  // namespace
}  // namespace cfsnav::flight
