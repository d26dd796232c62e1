#include "actor/env/init/initialisation.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

// A 20 m square of ground rising 0.1 m per metre in x and falling 0.05 in y.
Terrain SlopedTerrain() {
  std::vector<float> heights;
  for (int j = 0; j <= 20; ++j) {
    for (int i = 0; i <= 20; ++i) heights.push_back(static_cast<float>(0.1 * i - 0.05 * j));
  }
  return Terrain(-10, -10, 1.0, 20, 20, heights);
}

TEST(CircleInitialisationTest, StartsEvenlyOnTheCircleWithGoalsOpposite) {
  config::EnvConfig env;
  env.set_num_uavs(10);
  env.set_circle_radius(6);
  env.set_circle_height(2);
  std::mt19937_64 rng(1);
  const auto sg = CircleInitialisation(false).Draw(env, {}, Terrain(), 0.25, &rng);
  ASSERT_TRUE(sg.ok());
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d s = sg->starts[i], g = sg->goals[i];
    EXPECT_NEAR(std::hypot(s.x(), s.y()), 6.0, 1e-9);
    EXPECT_DOUBLE_EQ(s.z(), 2.0);
    EXPECT_TRUE((s.head<2>() + g.head<2>()).isZero(1e-9));  // diametrically opposite
    EXPECT_DOUBLE_EQ(g.z(), 2.0);
    // Facing the goal.
    EXPECT_NEAR(std::remainder(sg->yaws[i] - std::atan2(g.y() - s.y(), g.x() - s.x()), 2 * M_PI), 0.0, 1e-9);
    // Even spacing: neighbours 2 r sin(pi / n) apart.
    EXPECT_NEAR((sg->starts[(i + 1) % 10] - s).norm(), 12.0 * std::sin(M_PI / 10), 1e-9);
  }
}

TEST(CircleInitialisationTest, TooSmallACircleIsRefused) {
  config::EnvConfig env;
  env.set_num_uavs(64);
  env.set_circle_radius(1);
  std::mt19937_64 rng(1);
  EXPECT_EQ(CircleInitialisation(false).Draw(env, {}, Terrain(), 0.25, &rng).status().code(),
            StatusCode::kInvalidArgument);
}

// circle_jitter: the ring moved by at most the configured jitter; the goals stay the ring's
// opposite points, so the paths no longer all pass through the centre.
TEST(CircleInitialisationTest, JitterMovesStartsWithinItsBoundsAndGoalsStayOnTheRing) {
  config::EnvConfig env;
  env.set_num_uavs(8);
  env.set_circle_radius(6);
  env.set_circle_height(2);
  env.set_circle_jitter_position_m(0.5f);
  env.set_circle_jitter_height_m(0.3f);
  env.set_circle_jitter_heading_deg(15);
  std::mt19937_64 jittered_rng(3), ring_rng(3);
  const auto jittered = CircleInitialisation(true).Draw(env, {}, Terrain(), 0.25, &jittered_rng);
  const auto ring = CircleInitialisation(false).Draw(env, {}, Terrain(), 0.25, &ring_rng);
  ASSERT_TRUE(jittered.ok() && ring.ok());
  double largest_move = 0, largest_miss = 0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s = jittered->starts[i], g = jittered->goals[i];
    const Eigen::Vector3d on_ring = ring->starts[i];  // the same rotation: the first draw
    EXPECT_LE((s - on_ring).head<2>().norm(), 0.5 + 1e-9);
    EXPECT_LE(std::abs(s.z() - 2.0), 0.3 + 1e-9);
    EXPECT_TRUE(g.isApprox(ring->goals[i]));
    EXPECT_LE(std::abs(std::remainder(jittered->yaws[i] - ring->yaws[i], 2 * M_PI)), 15 * M_PI / 180 + 1e-9);
    largest_move = std::max(largest_move, (s - on_ring).norm());
    // How far the start-goal line passes from the centre (horizontally).
    const Eigen::Vector2d d = (g - s).head<2>().normalized(), p = -s.head<2>();
    largest_miss = std::max(largest_miss, std::abs(d.x() * p.y() - d.y() * p.x()));
  }
  EXPECT_GT(largest_move, 0.05);
  EXPECT_GT(largest_miss, 0.01);
}

// disc: starts uniform over the disc (outside the centre's half start-goal distance), apart
// from each other and from every goal; each goal the start's mirror through the centre.
TEST(DiscInitialisationTest, StartsInTheDiscApartWithMirroredGoals) {
  config::EnvConfig env;
  env.set_num_uavs(8);
  env.set_circle_radius(6);
  env.set_circle_height(2);
  env.set_min_separation(1.0f);
  env.set_min_start_goal_distance(3.0f);
  std::vector<double> radii;
  for (uint64_t seed = 1; seed <= 50; ++seed) {
    std::mt19937_64 rng(seed);
    const auto sg = DiscInitialisation().Draw(env, {}, Terrain(), 0.25, &rng);
    ASSERT_TRUE(sg.ok()) << sg.status().message();
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d s = sg->starts[i], g = sg->goals[i];
      const double r = std::hypot(s.x(), s.y());
      EXPECT_LE(r, 6.0 + 1e-9);
      EXPECT_GE(r, 1.5 - 1e-9);
      EXPECT_DOUBLE_EQ(s.z(), 2.0);
      EXPECT_TRUE((s.head<2>() + g.head<2>()).isZero(1e-9));
      EXPECT_DOUBLE_EQ(g.z(), 2.0);
      EXPECT_NEAR(std::remainder(sg->yaws[i] - std::atan2(g.y() - s.y(), g.x() - s.x()), 2 * M_PI), 0.0, 1e-9);
      for (int j = 0; j < i; ++j) {
        EXPECT_GE((s - sg->starts[j]).norm(), 1.0 - 1e-9);
        EXPECT_GE((s - sg->goals[j]).norm(), 1.0 - 1e-9);
      }
      radii.push_back(r);
    }
  }
  // Uniform over the annulus' area: the median radius is sqrt((1.5^2 + 6^2) / 2) = 4.37 m, not
  // the 3.75 m a uniform radius would give.
  std::sort(radii.begin(), radii.end());
  EXPECT_NEAR(radii[radii.size() / 2], std::sqrt((1.5 * 1.5 + 36) / 2), 0.35);
  // A disc too small for its start-goal distance, or for its UAVs, is refused.
  std::mt19937_64 rng(1);
  env.set_min_start_goal_distance(12.5f);
  EXPECT_EQ(DiscInitialisation().Draw(env, {}, Terrain(), 0.25, &rng).status().code(), StatusCode::kInvalidArgument);
  env.set_min_start_goal_distance(3.0f);
  env.set_circle_radius(2);
  env.set_num_uavs(40);
  EXPECT_EQ(DiscInitialisation().Draw(env, {}, Terrain(), 0.25, &rng).status().code(), StatusCode::kInvalidArgument);
}

TEST(RandomInitialisationTest, RespectsSeparationVolumeAndSeed) {
  config::EnvConfig env;
  env.set_num_uavs(14);
  const ArenaSize arena;
  std::mt19937_64 rng(5), rng2(5);
  const auto sg = RandomInitialisation().Draw(env, arena, Terrain(), 0.25, &rng);
  const auto again = RandomInitialisation().Draw(env, arena, Terrain(), 0.25, &rng2);
  ASSERT_TRUE(sg.ok() && again.ok());
  for (int i = 0; i < 14; ++i) {
    EXPECT_EQ(sg->starts[i], again->starts[i]);
    for (const auto* set : {&sg->starts, &sg->goals}) {
      const Eigen::Vector3d p = (*set)[i];
      EXPECT_LE(std::abs(p.x()), 8.0 - 0.5);
      EXPECT_LE(std::abs(p.y()), 8.0 - 0.5);
      EXPECT_GE(p.z(), 0.5);
      EXPECT_LE(p.z(), 3.5);
      for (int j = 0; j < i; ++j) EXPECT_GE((p - (*set)[j]).norm(), env.min_separation());
    }
    EXPECT_GE((sg->starts[i] - sg->goals[i]).norm(), env.min_start_goal_distance());
  }
}

// A head-on pair's second UAV flies the first's path the other way; every start and every goal
// keeps its separation; an odd UAV out is drawn alone.
TEST(RandomInitialisationTest, HeadOnPairsFlyEachOthersPathTheOtherWay) {
  config::EnvConfig env;
  env.set_num_uavs(9);
  env.set_head_on_pair_fraction(1);
  std::mt19937_64 rng(3);
  const auto sg = RandomInitialisation().Draw(env, ArenaSize(), Terrain(), 0.25, &rng);
  ASSERT_TRUE(sg.ok()) << sg.status().message();
  ASSERT_EQ(sg->starts.size(), 9u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(sg->starts[2 * k + 1], sg->goals[2 * k]);
    EXPECT_EQ(sg->goals[2 * k + 1], sg->starts[2 * k]);
  }
  for (int i = 0; i < 9; ++i) {
    EXPECT_GE((sg->starts[i] - sg->goals[i]).norm(), env.min_start_goal_distance());
    for (int j = 0; j < i; ++j) {
      EXPECT_GE((sg->starts[i] - sg->starts[j]).norm(), env.min_separation());
      EXPECT_GE((sg->goals[i] - sg->goals[j]).norm(), env.min_separation());
    }
  }
  EXPECT_NE(sg->starts[8], sg->goals[7]);
}

// A level pair starts at one height above the ground, the two facing each other, as in the
// circle test.
TEST(RandomInitialisationTest, LevelHeadOnPairsFaceEachOtherAtOneHeight) {
  const Terrain terrain = SlopedTerrain();
  config::EnvConfig env;
  env.set_num_uavs(8);
  env.set_head_on_pair_fraction(1);
  env.set_head_on_pairs_level(true);
  std::mt19937_64 rng(6);
  const auto sg = RandomInitialisation().Draw(env, ArenaSize(), terrain, 0.25, &rng);
  ASSERT_TRUE(sg.ok()) << sg.status().message();
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d a = sg->starts[2 * k], b = sg->starts[2 * k + 1];
    EXPECT_EQ(b, sg->goals[2 * k]);
    EXPECT_NEAR(a.z() - terrain.HeightAt(a.x(), a.y()), b.z() - terrain.HeightAt(b.x(), b.y()), 1e-9);
    EXPECT_NEAR(std::remainder(sg->yaws[2 * k] - std::atan2(b.y() - a.y(), b.x() - a.x()), 2 * M_PI), 0.0, 1e-9);
    EXPECT_NEAR(std::remainder(sg->yaws[2 * k + 1] - sg->yaws[2 * k] - M_PI, 2 * M_PI), 0.0, 1e-9);
  }
}

// A fraction draws about that share of the pairs head-on.
TEST(RandomInitialisationTest, HeadOnPairFractionSetsTheShareOfPairs) {
  config::EnvConfig env;
  env.set_num_uavs(8);
  env.set_head_on_pair_fraction(0.25);
  std::mt19937_64 rng(4);
  int head_on = 0, pairs = 0;
  for (int episode = 0; episode < 400; ++episode) {
    const auto sg = RandomInitialisation().Draw(env, ArenaSize(), Terrain(), 0.25, &rng);
    ASSERT_TRUE(sg.ok());
    for (int k = 0; k < 4; ++k, ++pairs) head_on += sg->starts[2 * k + 1] == sg->goals[2 * k] ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(head_on) / pairs, 0.25, 0.04);  // 1600 pairs: 3.7 sigma
}

// On terrain, heights are drawn above the local ground: the volume follows it.
TEST(InitialisationTest, HeightsFollowTheTerrain) {
  const Terrain terrain = SlopedTerrain();
  config::EnvConfig env;
  env.set_num_uavs(8);
  const ArenaSize arena;
  std::mt19937_64 rng(2);
  const auto random = RandomInitialisation().Draw(env, arena, terrain, 0.25, &rng);
  const auto circle = CircleInitialisation(false).Draw(env, arena, terrain, 0.25, &rng);
  ASSERT_TRUE(random.ok() && circle.ok());
  for (int i = 0; i < 8; ++i) {
    for (const Eigen::Vector3d& p : {random->starts[i], random->goals[i]}) {
      const double altitude = p.z() - terrain.HeightAt(p.x(), p.y());
      EXPECT_GE(altitude, 0.5);
      EXPECT_LE(altitude, 3.5);
    }
    const Eigen::Vector3d s = circle->starts[i];
    EXPECT_NEAR(s.z() - terrain.HeightAt(s.x(), s.y()), env.circle_height(), 1e-9);
  }
}

}  // namespace
}  // namespace cfsnav::actor::env
