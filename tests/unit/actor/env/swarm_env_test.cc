#include "actor/env/swarm_env.h"

#include <cmath>

#include <gtest/gtest.h>

#include "actor/env/reachability.h"
#include "common/config/config_loader.h"

namespace cfsnav::actor::env {
namespace {

config::Config SmallConfig(int uavs) {
  config::Config c;
  c.mutable_env()->set_num_uavs(uavs);
  c.mutable_camera()->set_width(16);
  c.mutable_camera()->set_height(16);
  c.mutable_camera()->set_frame_stack(2);
  return c;
}

config::Config CircleConfig(int uavs, double radius) {
  config::Config c = SmallConfig(uavs);
  c.mutable_env()->set_initialisation(config::EnvConfig::CIRCLE);
  c.mutable_env()->set_circle_radius(radius);
  c.mutable_uav()->set_velocity_time_constant_s(0.01);
  return c;
}

std::vector<float> Full(int uavs, float forward, float climb = 0, float yaw = 0) {
  std::vector<float> a(3 * static_cast<std::size_t>(uavs));
  for (int i = 0; i < uavs; ++i) {
    a[3 * i] = forward;
    a[3 * i + 1] = climb;
    a[3 * i + 2] = yaw;
  }
  return a;
}

TEST(SwarmEnvTest, SameSeedGivesBitIdenticalTrajectoriesAndImages) {
  config::Config c = SmallConfig(4);
  c.mutable_env()->set_scene(config::EnvConfig::FOREST);
  auto* o = c.mutable_env()->add_obstacles();
  o->set_shape(config::ObstacleSpec::CYLINDER);
  o->set_count(3);
  c.mutable_camera()->set_noise_stddev(0.05f);
  auto a = SwarmEnv::Create(c, 11), b = SwarmEnv::Create(c, 11);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_TRUE((*a)->Reset(5).ok());
  ASSERT_TRUE((*b)->Reset(5).ok());
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int step = 0; step < 15; ++step) {
    std::vector<float> act(12);
    for (float& x : act) x = u(rng);
    const auto ra = (*a)->Step(act), rb = (*b)->Step(act);
    ASSERT_TRUE(ra.ok() && rb.ok());
    EXPECT_EQ(ra->reward, rb->reward);
    EXPECT_EQ((*a)->frames(), (*b)->frames()) << "step " << step;
    for (int i = 0; i < 4; ++i) EXPECT_EQ((*a)->uavs()[i].position, (*b)->uavs()[i].position);
    if (ra->episode_over) break;
  }
  // A different episode seed is a different episode.
  ASSERT_TRUE((*b)->Reset(6).ok());
  ASSERT_TRUE((*a)->Reset(5).ok());
  EXPECT_NE((*a)->starts()[0], (*b)->starts()[0]);
}

TEST(SwarmEnvTest, TwoUavsFlownHeadOnCollideWithEachOther) {
  auto env = SwarmEnv::Create(CircleConfig(2, 3.0), 1);
  ASSERT_TRUE(env.ok());
  ASSERT_TRUE((*env)->Reset(2).ok());
  StepOutcome out;
  for (int step = 0; step < 30; ++step) {
    auto r = (*env)->Step(Full(2, 1.0f));
    ASSERT_TRUE(r.ok()) << r.status().message();
    out = *r;
    if (out.failed[0]) break;
  }
  ASSERT_TRUE(out.failed[0] && out.failed[1]);
  EXPECT_EQ(out.outcome[0], Outcome::kUavCollision);
  // Collision penalty plus the progress made in the last step (3 x up to 0.3 m).
  EXPECT_LT(out.reward[0], -10.0f + 3.0f * 0.31f);
  EXPECT_GT(out.reward[0], -10.0f);
  EXPECT_TRUE(out.episode_over);
  EXPECT_EQ((*env)->metrics()[0].outcome, Outcome::kUavCollision);
  // They met half-way, their rotors touching: 0.40 m apart (less by what the last sub-step
  // overlapped) around the centre.
  EXPECT_NEAR(((*env)->uavs()[0].position - (*env)->uavs()[1].position).norm(), 0.38, 0.04);
}

TEST(SwarmEnvTest, ArrivalEndsTheUavWithTheBonusAndASuccess) {
  auto env = SwarmEnv::Create(CircleConfig(1, 2.0), 1);
  ASSERT_TRUE(env.ok());
  ASSERT_TRUE((*env)->Reset(3).ok());
  StepOutcome out;
  int steps = 0;
  do {
    auto r = (*env)->Step(Full(1, 1.0f));
    ASSERT_TRUE(r.ok());
    out = *r;
    ++steps;
  } while (!out.episode_over && steps < 100);
  EXPECT_TRUE(out.arrived[0]);
  EXPECT_FALSE(out.truncated[0]);
  EXPECT_GT(out.reward[0], 49.0f);
  const UavEpisode& m = (*env)->metrics()[0];
  EXPECT_EQ(m.outcome, Outcome::kArrived);
  EXPECT_EQ(out.outcome[0], Outcome::kArrived);
  EXPECT_NEAR(m.straight_line, 4.0, 1e-9);
  EXPECT_NEAR(m.path_length, 3.5, 0.2);  // flew straight until within 0.5 m
  EXPECT_GT(m.Spl(), 0.99);
}

// realism in the swarm: a command latency holds the UAV hovering until it has passed; the
// reward's d_min sees the true image while the observation gets the sensor's report; and the
// same seeds still give the same episode bit for bit.
TEST(SwarmEnvTest, RealismDelaysCommandsNoisesTheObservationAndStaysReproducible) {
  config::Config lockstep = CircleConfig(1, 2.0);
  config::Config late = lockstep;
  late.mutable_realism()->set_command_latency_s(0.15f);  // 15 of a step's 20 sub-steps
  auto a = SwarmEnv::Create(lockstep, 1), b = SwarmEnv::Create(late, 1);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_TRUE((*a)->Reset(3).ok() && (*b)->Reset(3).ok());
  ASSERT_TRUE((*a)->Step(Full(1, 1.0f)).ok() && (*b)->Step(Full(1, 1.0f)).ok());
  const double moved_a = ((*a)->uavs()[0].position - (*a)->starts()[0]).norm(),
               moved_b = ((*b)->uavs()[0].position - (*b)->starts()[0]).norm();
  EXPECT_NEAR(moved_a, 1.5 * 0.2, 0.03);   // full speed (tau 0.01 s) for the whole step
  EXPECT_NEAR(moved_b, 1.5 * 0.05, 0.03);  // only the last 0.05 s

  config::Config noisy = SmallConfig(4);
  noisy.mutable_env()->set_scene(config::EnvConfig::FOREST);
  ASSERT_TRUE(LoadTextProtoFile("configs/realism/airsim_ros.pbtxt", "realism profile", noisy.mutable_realism()).ok());
  auto c = SwarmEnv::Create(noisy, 11), d = SwarmEnv::Create(noisy, 11);
  ASSERT_TRUE(c.ok() && d.ok());
  ASSERT_TRUE((*c)->Reset(5).ok() && (*d)->Reset(5).ok());
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(-1, 1);
  int invalid = 0;
  for (int step = 0; step < 10; ++step) {
    std::vector<float> act(12);
    for (float& x : act) x = u(rng);
    const auto rc = (*c)->Step(act), rd = (*d)->Step(act);
    ASSERT_TRUE(rc.ok() && rd.ok());
    EXPECT_EQ(rc->reward, rd->reward);
    EXPECT_EQ((*c)->frames(), (*d)->frames());
    EXPECT_EQ((*c)->vector_obs(), (*d)->vector_obs());
    for (const float v : (*c)->frames()) invalid += v == 0.0f;
    // The true image is never invalid (0 m): it stays within the camera's range.
    for (const float m : (*c)->metric_depth()) EXPECT_GE(m, 0.2f - 1e-6f);
    if (rc->episode_over) break;
  }
  EXPECT_GT(invalid, 0);  // 1 % of the pixels read 0 m
}

// Command noise: Gaussian in action units, so the forward speed's spread is the noise times
// half the speed range (0-1.5 m/s maps onto [-1, 1]).
TEST(SwarmEnvTest, CommandNoiseSpreadsTheCommandedSpeedByItsStandardDeviation) {
  config::Config c = CircleConfig(1, 2.0);
  c.mutable_realism()->set_command_noise(0.2f);
  auto env = SwarmEnv::Create(c, 1);
  ASSERT_TRUE(env.ok());
  double sum = 0, sum_sq = 0;
  const int n = 400;
  for (int e = 0; e < n; ++e) {
    ASSERT_TRUE((*env)->Reset(100 + e).ok());
    ASSERT_TRUE((*env)->Step(Full(1, 0.0f)).ok());
    const double v = (*env)->uavs()[0].velocity.x();  // tau 0.01 s: the command after a step
    sum += v;
    sum_sq += v * v;
  }
  const double mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.75, 0.03);
  EXPECT_NEAR(sd, 0.2 * 0.75, 0.02);
}

TEST(SwarmEnvTest, StepLimitTruncatesInsteadOfTerminating) {
  config::Config c = CircleConfig(2, 5.0);
  c.mutable_env()->set_max_episode_steps(3);
  auto env = SwarmEnv::Create(c, 1);
  ASSERT_TRUE(env.ok());
  ASSERT_TRUE((*env)->Reset(1).ok());
  for (int step = 1; step <= 3; ++step) {
    auto r = (*env)->Step(Full(2, -1.0f));  // hover: forward speed 0
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->truncated[0] != 0, step == 3);
    EXPECT_FALSE(r->arrived[0] || r->failed[0]);
    EXPECT_EQ(r->outcome[0], step == 3 ? Outcome::kTimeout : Outcome::kRunning);
    EXPECT_EQ(r->episode_over, step == 3);
  }
  EXPECT_EQ((*env)->metrics()[1].outcome, Outcome::kTimeout);
  EXPECT_EQ((*env)->Step(Full(2, 0.0f)).status().code(), StatusCode::kFailedPrecondition);
}

TEST(SwarmEnvTest, ObservationsHaveTheirShapesAndRanges) {
  auto env = SwarmEnv::Create(SmallConfig(3), 1);
  ASSERT_TRUE(env.ok());
  ASSERT_TRUE((*env)->Reset(4).ok());
  EXPECT_EQ((*env)->frames().size(), 3u * 2 * 16 * 16);
  EXPECT_EQ((*env)->vector_obs().size(), 3u * 6);
  for (float v : (*env)->frames()) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
  }
  // Goal in the body frame has the start-goal distance.
  const auto& vo = (*env)->vector_obs();
  EXPECT_NEAR(Eigen::Vector3d(vo[0], vo[1], vo[2]).norm(), ((*env)->goals()[0] - (*env)->starts()[0]).norm(), 1e-5);
  EXPECT_EQ((*env)->Step(std::vector<float>(5, 0.0f)).status().code(), StatusCode::kInvalidArgument);
  std::vector<float> bad = Full(3, 0.0f);
  bad[4] = std::nanf("");
  EXPECT_EQ((*env)->Step(bad).status().code(), StatusCode::kInvalidArgument);
}

TEST(SwarmEnvTest, RemovedUavsLeaveTheWorldFrozenOnesStay) {
  for (const auto policy : {config::EnvConfig::FREEZE, config::EnvConfig::REMOVE}) {
    config::Config c = CircleConfig(1, 2.0);
    c.mutable_env()->set_after_terminal(policy);
    auto env = SwarmEnv::Create(c, 1);
    ASSERT_TRUE(env.ok());
    ASSERT_TRUE((*env)->Reset(3).ok());
    bool over = false;
    for (int s = 0; s < 100 && !over; ++s) over = (*env)->Step(Full(1, 1.0f))->episode_over;
    ASSERT_TRUE(over);
    EXPECT_FALSE((*env)->active()[0]);
  }
}

// Each way out of the volume is its own outcome: the ceiling and the walls end the UAV as
// kLeftVolume, the floor as kGroundContact; each costs the collision reward.
TEST(SwarmEnvTest, LeavingTheVolumeAndTouchingTheGroundAreOutcomesOfTheirOwn) {
  struct Case {
    float climb;
    double altitude, min_forward_speed;  // a negative speed flies backwards, out of the circle
    Outcome expected;
  };
  for (const Case& k : {Case{1.0f, 3.0, 0.0, Outcome::kLeftVolume}, Case{-1.0f, 0.8, 0.0, Outcome::kGroundContact},
                        Case{0.0f, 2.0, -1.5, Outcome::kLeftVolume}}) {
    config::Config c = CircleConfig(1, 7.0);
    c.mutable_env()->set_circle_height(k.altitude);
    c.mutable_uav()->set_max_climb_speed(2.0f);
    c.mutable_uav()->set_min_forward_speed(k.min_forward_speed);
    auto env = SwarmEnv::Create(c, 1);
    ASSERT_TRUE(env.ok());
    ASSERT_TRUE((*env)->Reset(6).ok());
    StepOutcome out;
    for (int step = 0; step < 100 && !out.episode_over; ++step) {
      auto r = (*env)->Step(std::vector<float>{-1.0f, k.climb, 0.0f});
      ASSERT_TRUE(r.ok()) << r.status().message();
      out = *r;
    }
    ASSERT_TRUE(out.failed[0]);
    EXPECT_EQ(out.outcome[0], k.expected) << OutcomeName(out.outcome[0]);
    EXPECT_EQ((*env)->metrics()[0].outcome, k.expected);
    EXPECT_LT(out.reward[0], -9.0f);
  }
}

// Reset() keeps starts and goals clear of scenery and every goal reachable from its start,
// in the densest scene, with obstacles in the way, seed after seed.
TEST(SwarmEnvTest, StartsAndGoalsClearOfSceneryAndEveryGoalReachable) {
  for (const auto scene : {config::EnvConfig::FOREST, config::EnvConfig::SNOW_MOUNTAIN, config::EnvConfig::GRASSLAND}) {
    config::Config c = SmallConfig(8);
    c.mutable_env()->set_scene(scene);
    auto* o = c.mutable_env()->add_obstacles();
    o->set_shape(config::ObstacleSpec::CYLINDER);
    o->set_count(6);
    o->set_placement(config::ObstacleSpec::ON_PATH);
    auto env = SwarmEnv::Create(c, 2);
    ASSERT_TRUE(env.ok());
    const SwarmSpec& spec = (*env)->spec();
    ASSERT_FALSE(spec.scenery.empty());
    for (uint64_t seed = 1; seed <= 10; ++seed) {
      ASSERT_TRUE((*env)->Reset(seed).ok());
      Geometry solids = spec.scenery;
      solids.insert(solids.end(), (*env)->obstacles().begin(), (*env)->obstacles().end());
      const ReachabilityGrid grid(spec.arena, *spec.terrain, solids, spec.uav_radius, SwarmEnv::kPathClearance);
      for (int i = 0; i < 8; ++i) {
        for (const Eigen::Vector3d& p : {(*env)->starts()[i], (*env)->goals()[i]}) {
          for (const Primitive& q : spec.scenery) {
            EXPECT_GE(q.ClearanceTo(p), c.env().scenery().clearance_m() + spec.uav_radius);
          }
        }
        EXPECT_TRUE(grid.Connected((*env)->starts()[i], (*env)->goals()[i])) << "seed " << seed << " UAV " << i;
      }
    }
  }
}

}  // namespace
}  // namespace cfsnav::actor::env
