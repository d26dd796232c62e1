#include "actor/env/realism.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

obs::CameraModel Camera(double noise_stddev = 0) {
  obs::CameraModel m;
  m.width = m.height = 16;
  m.horizontal_fov = M_PI / 2;
  m.min_range = 0.2;
  m.max_range = 20;
  m.noise_stddev = noise_stddev;
  return m;
}

// The defaults are the lockstep world: a command takes effect at once, and nothing draws.
TEST(CommandScheduleTest, LockstepAppliesACommandAtOnceAndDrawsNothing) {
  CommandSchedule schedule(config::RealismConfig(), 0.2);
  std::mt19937_64 rng(1), untouched(1);
  schedule.Reset(3, &rng);
  EXPECT_TRUE(schedule.At(0, 0.0).isZero());  // hovering before the first command
  schedule.Issue(0, 0.0, {1, 2, 3}, &rng);
  EXPECT_EQ(schedule.At(0, 0.0), Eigen::Vector3d(1, 2, 3));
  schedule.Issue(0, 0.2, {4, 5, 6}, &rng);
  EXPECT_EQ(schedule.At(0, 0.19), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(schedule.At(0, 0.2), Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(rng(), untouched());
}

// A latency holds the previous command until it has passed; jitter never reorders one UAV's
// commands, and every delay stays within latency +- jitter (or waits for the one before).
TEST(CommandScheduleTest, LatencyDelaysCommandsWhichTakeEffectInTheOrderIssued) {
  config::RealismConfig r;
  r.set_command_latency_s(0.15f);
  r.set_command_latency_jitter_s(0.15f);  // as large as allowed: the most overtaking there could be
  CommandSchedule schedule(r, 0.2);
  std::mt19937_64 rng(7);
  schedule.Reset(1, &rng);
  const double dt = 0.01, period = 0.2;
  std::vector<int> applied;  // the command (its index) in effect at each sub-step
  for (int step = 0; step < 400; ++step) {
    schedule.Issue(0, step * period, {static_cast<double>(step + 1), 0, 0}, &rng);
    for (int sub = 0; sub < 20; ++sub)
      applied.push_back(static_cast<int>(schedule.At(0, step * period + sub * dt).x()));
  }
  int delayed_past_a_step = 0;
  for (std::size_t k = 1; k < applied.size(); ++k) {
    EXPECT_GE(applied[k], applied[k - 1]) << "sub-step " << k;  // in order, never back
    // The command in effect at sub-step k was issued at most 0.3 s (latency + jitter) before,
    // unless the one before it held it back.
    const double now = k * dt, issued = (applied[k] - 1) * period;
    if (applied[k] > 0) EXPECT_LE(now - issued, 0.3 + period + 1e-9);
    if (applied[k] > 0 && now - issued > period) ++delayed_past_a_step;
  }
  EXPECT_EQ(applied.front(), 0);  // the first command is at least 0 s late: hover first
  EXPECT_GT(delayed_past_a_step, 0);
  EXPECT_GE(applied.back(), 399);  // the last may still be in flight
}

// Asynchronous decisions: each UAV's phase uniform over the action period, and its commands
// take effect at it.
TEST(CommandScheduleTest, AsynchronousDecisionsTakeEffectAtEachUavsOwnPhase) {
  config::RealismConfig r;
  r.set_asynchronous_decisions(true);
  CommandSchedule schedule(r, 0.2);
  std::mt19937_64 rng(3);
  const int n = 2000;
  schedule.Reset(n, &rng);
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double p = schedule.phase(i);
    ASSERT_GE(p, 0.0);
    ASSERT_LT(p, 0.2);
    sum += p;
    sum_sq += p * p;
  }
  const double mean = sum / n, var = sum_sq / n - mean * mean;
  EXPECT_NEAR(mean, 0.1, 0.005);             // uniform on [0, 0.2): mean 0.1
  EXPECT_NEAR(var, 0.2 * 0.2 / 12, 0.0004);  // variance 0.2^2 / 12
  schedule.Issue(0, 1.0, {1, 0, 0}, &rng);
  EXPECT_TRUE(schedule.At(0, 1.0 + schedule.phase(0) - 1e-6).isZero());
  EXPECT_EQ(schedule.At(0, 1.0 + schedule.phase(0)).x(), 1.0);
}

// The depth sensor's noise has the standard deviation of its model at each distance (constant
// + per_m2 d^2), invalid pixels come at their rate and read 0 m, and the ideal sensor copies.
TEST(DepthSensorTest, NoiseGrowsWithTheSquareOfDistanceAndInvalidPixelsReadZero) {
  config::RealismConfig r;
  r.set_depth_noise_per_m2(0.01f);
  r.set_invalid_pixel_fraction(0.05f);
  const DepthSensor sensor(Camera(0.02), r);
  EXPECT_FALSE(sensor.ideal());
  EXPECT_NEAR(sensor.NoiseStddev(2.0), 0.02 + 0.04, 1e-6);
  std::mt19937_64 rng(11);
  for (const double d : {1.0, 2.0, 5.0, 10.0}) {
    const std::size_t n = 200000;
    const std::vector<float> truth(n, static_cast<float>(d));
    std::vector<float> reported(n);
    sensor.Report(truth, reported, &rng);
    double sum = 0, sum_sq = 0;
    std::size_t invalid = 0, valid = 0;
    for (const float v : reported) {
      if (v == 0.0f) {
        ++invalid;
        continue;
      }
      ++valid;
      sum += v - d;
      sum_sq += (v - d) * (v - d);
    }
    const double mean = sum / valid, sd = std::sqrt(sum_sq / valid - mean * mean);
    EXPECT_NEAR(mean, 0.0, 5 * sensor.NoiseStddev(d) / std::sqrt(valid)) << d;
    EXPECT_NEAR(sd / sensor.NoiseStddev(d), 1.0, 0.01) << d;
    EXPECT_NEAR(static_cast<double>(invalid) / n, 0.05, 0.003) << d;
  }
  // Clipped to the camera's range: a pixel at the far limit never reads beyond it.
  std::vector<float> far(1000, 20.0f), out(1000);
  sensor.Report(far, out, &rng);
  for (const float v : out) EXPECT_LE(v, 20.0f);

  const DepthSensor ideal(Camera(), config::RealismConfig());
  EXPECT_TRUE(ideal.ideal());
  std::mt19937_64 a(5), b(5);
  const std::vector<float> truth = {0.5f, 3.0f, 19.0f};
  std::vector<float> copy(3);
  ideal.Report(truth, copy, &a);
  EXPECT_EQ(copy, truth);
  EXPECT_EQ(a(), b());
}

TEST(InputNoiseTest, GoalAndVelocityNoiseHaveTheirConfiguredStandardDeviations) {
  config::RealismConfig r;
  r.set_goal_noise_horizontal_m(0.3f);
  r.set_goal_noise_vertical_m(0.4f);
  r.set_velocity_noise_mps(0.1f);
  r.set_yaw_rate_noise_radps(0.01f);
  const InputNoise noise(r);
  std::mt19937_64 rng(2);
  const int n = 100000;
  for (const bool lateral : {false, true}) {
    Eigen::Matrix<double, 6, 1> sum_sq = Eigen::Matrix<double, 6, 1>::Zero();
    for (int k = 0; k < n; ++k) {
      Eigen::Vector3d goal(5, -1, 2), velocity(1, 0.2, 0.1);
      noise.Perturb(&goal, &velocity, lateral, &rng);
      const Eigen::Vector3d dg = goal - Eigen::Vector3d(5, -1, 2), dv = velocity - Eigen::Vector3d(1, 0.2, 0.1);
      sum_sq.head<3>() += dg.cwiseAbs2();
      sum_sq.tail<3>() += dv.cwiseAbs2();
    }
    const Eigen::Matrix<double, 6, 1> sd = (sum_sq / n).cwiseSqrt();
    const double expected[6] = {0.3, 0.3, 0.4, 0.1, 0.1, lateral ? 0.1 : 0.01};
    for (int d = 0; d < 6; ++d) EXPECT_NEAR(sd[d] / expected[d], 1.0, 0.02) << "component " << d;
  }
  EXPECT_TRUE(InputNoise(config::RealismConfig()).ideal());
}

}  // namespace
}  // namespace cfsnav::actor::env
