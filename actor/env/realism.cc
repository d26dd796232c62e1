#include "actor/env/realism.h"

#include <algorithm>
#include <cmath>

namespace cfsnav::actor::env {

CommandSchedule::CommandSchedule(const config::RealismConfig& realism, double action_period_s)
    : realism_(realism), action_period_s_(action_period_s) {}

void CommandSchedule::Reset(int uavs, std::mt19937_64* rng) {
  phase_.assign(uavs, 0.0);
  if (realism_.asynchronous_decisions()) {
    std::uniform_real_distribution<double> phase(0.0, action_period_s_);
    for (double& p : phase_) p = phase(*rng);
  }
  last_effective_at_.assign(uavs, 0.0);
  pending_.assign(uavs, {});
  current_.assign(uavs, Eigen::Vector3d::Zero());
}

void CommandSchedule::Issue(int uav, double t, const Eigen::Vector3d& command, std::mt19937_64* rng) {
  double delay = phase_[uav] + realism_.command_latency_s();
  if (realism_.command_latency_jitter_s() > 0) {
    // Validate() keeps the jitter within the latency, so the delay is never negative.
    delay += std::uniform_real_distribution<double>(-realism_.command_latency_jitter_s(),
                                                    realism_.command_latency_jitter_s())(*rng);
  }
  // One UAV's commands travel one topic in order: a late one holds back those behind it.
  const double effective_at = std::max(t + delay, last_effective_at_[uav]);
  last_effective_at_[uav] = effective_at;
  pending_[uav].push_back({effective_at, command});
}

const Eigen::Vector3d& CommandSchedule::At(int uav, double t) {
  // Physics sub-step times are sums of dt: a command due at t takes effect at the sub-step
  // whose time rounds to it.
  constexpr double kTimeTolerance = 1e-9;
  auto& queue = pending_[uav];
  while (!queue.empty() && queue.front().effective_at <= t + kTimeTolerance) {
    current_[uav] = queue.front().command;
    queue.pop_front();
  }
  return current_[uav];
}

DepthSensor::DepthSensor(const obs::CameraModel& camera, const config::RealismConfig& realism)
    : min_range_(camera.min_range),
      max_range_(camera.max_range),
      constant_(camera.noise_stddev),
      per_m2_(realism.depth_noise_per_m2()),
      invalid_fraction_(realism.invalid_pixel_fraction()),
      ideal_(constant_ == 0 && per_m2_ == 0 && invalid_fraction_ == 0) {
  if (constant_ == 0 && per_m2_ == 0) return;
  normal_table_.resize(std::size_t{1} << kNormalTableBits);
  std::mt19937_64 table_rng(0x6e6f697365ull);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  double sum = 0, sum_sq = 0;
  std::vector<double> drawn(normal_table_.size());
  for (double& z : drawn) {
    z = standard_normal(table_rng);
    sum += z;
    sum_sq += z * z;
  }
  const double n = static_cast<double>(drawn.size()), mean = sum / n, sd = std::sqrt(sum_sq / n - mean * mean);
  for (std::size_t k = 0; k < drawn.size(); ++k) normal_table_[k] = static_cast<float>((drawn[k] - mean) / sd);
}

void DepthSensor::Report(std::span<const float> truth, std::span<float> reported, std::mt19937_64* rng) const {
  if (ideal_) {
    std::copy(truth.begin(), truth.end(), reported.begin());
    return;
  }
  if (normal_table_.empty()) {
    std::copy(truth.begin(), truth.end(), reported.begin());
  } else {
    constexpr uint64_t kMask = (uint64_t{1} << kNormalTableBits) - 1;
    uint64_t bits = 0;
    for (std::size_t p = 0; p < truth.size(); ++p) {
      if (p % 4 == 0) bits = (*rng)();  // four 16-bit indices per draw
      const double d = truth[p], z = normal_table_[bits & kMask];
      bits >>= kNormalTableBits;
      reported[p] = static_cast<float>(std::clamp(d + NoiseStddev(d) * z, min_range_, max_range_));
    }
  }
  if (invalid_fraction_ > 0) {
    // The gaps between invalid pixels are geometric: one draw per invalid pixel, not per pixel.
    std::geometric_distribution<std::size_t> gap(invalid_fraction_);
    for (std::size_t p = gap(*rng); p < truth.size(); p += 1 + gap(*rng)) reported[p] = 0.0f;
  }
}

InputNoise::InputNoise(const config::RealismConfig& realism)
    : goal_horizontal_(realism.goal_noise_horizontal_m()),
      goal_vertical_(realism.goal_noise_vertical_m()),
      velocity_(realism.velocity_noise_mps()),
      yaw_rate_(realism.yaw_rate_noise_radps()),
      ideal_(goal_horizontal_ == 0 && goal_vertical_ == 0 && velocity_ == 0 && yaw_rate_ == 0) {}

void InputNoise::Perturb(Eigen::Vector3d* goal, Eigen::Vector3d* velocity, bool third_is_speed,
                         std::mt19937_64* rng) const {
  if (ideal_) return;
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  // In a fixed order (goal x, y, z, then velocity), one draw per component.
  const double goal_stddev[3] = {goal_horizontal_, goal_horizontal_, goal_vertical_};
  const double velocity_stddev[3] = {velocity_, velocity_, third_is_speed ? velocity_ : yaw_rate_};
  for (int d = 0; d < 3; ++d) (*goal)[d] += goal_stddev[d] * standard_normal(*rng);
  for (int d = 0; d < 3; ++d) (*velocity)[d] += velocity_stddev[d] * standard_normal(*rng);
}

}  // namespace cfsnav::actor::env
