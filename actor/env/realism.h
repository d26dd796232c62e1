// The world's departures from a lockstep, noise-free simulator (config.realism; issue 31,
// docs/journal/table3.md "Table III as the paper's world makes it"). In AirSim over ROS, where the
// paper trained and tested, every UAV's node runs its own loop, commands arrive late, and the
// sensors are noisy; here each of those is a part of its own:
//   CommandSchedule  when each UAV's command takes effect: at its own decision phase within the
//                    action period (asynchronous_decisions) plus a latency with jitter; a UAV's
//                    commands take effect in the order they were issued, and until its first
//                    one it hovers. (SwarmEnv adds the command noise to each action it issues.)
//   DepthSensor      what the camera reports for a true image: Gaussian noise of std
//                    camera.noise_stddev + depth_noise_per_m2 d^2 (a stereo camera's error
//                    grows with the square of the distance), clipped to the camera's range, and
//                    invalid pixels reported as 0 m, as depth cameras' drivers report "no depth".
//   InputNoise       Gaussian noise on the goal (body frame) and velocity inputs.
// Images are rendered once per action period for the whole swarm (one render pass): under
// asynchronous decisions a UAV's observation is then its phase older than its decision,
// which is what an asynchronous loop's latency amounts to for the policy.
// Each part draws only from the generator it is given, and with the defaults draws nothing, so
// that a lockstep world's episodes are bit for bit those of before. Not thread-safe; one of
// each per swarm.
#pragma once

#include <deque>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "common/obs/camera_model.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

class CommandSchedule {
 public:
  CommandSchedule(const config::RealismConfig& realism, double action_period_s);

  // A new episode of n UAVs: each UAV's decision phase drawn (asynchronous_decisions), nothing
  // pending, every UAV hovering (a zero command).
  void Reset(int uavs, std::mt19937_64* rng);
  // UAV `uav` decided on `command` from the observation of time `t` (seconds since the episode
  // began): it takes effect at t + phase + latency + jitter, never before the UAV's previous one.
  void Issue(int uav, double t, const Eigen::Vector3d& command, std::mt19937_64* rng);
  // The command UAV `uav` flies at time t: the latest issued that has taken effect by then.
  // Times passed to successive calls for one UAV must not decrease.
  const Eigen::Vector3d& At(int uav, double t);
  // When UAV `uav`'s decisions take effect within the action period, before any latency.
  double phase(int uav) const { return phase_[uav]; }

 private:
  struct Pending {
    double effective_at;
    Eigen::Vector3d command;
  };
  config::RealismConfig realism_;
  double action_period_s_;
  std::vector<double> phase_, last_effective_at_;
  std::vector<std::deque<Pending>> pending_;
  std::vector<Eigen::Vector3d> current_;
};

class DepthSensor {
 public:
  DepthSensor(const obs::CameraModel& camera, const config::RealismConfig& realism);
  // Whether it reports the true image unchanged (no noise, no invalid pixels): then Report
  // copies and draws nothing.
  bool ideal() const { return ideal_; }
  // truth: metric z-depth in [min_range, max_range]; reported gets the same number of pixels.
  void Report(std::span<const float> truth, std::span<float> reported, std::mt19937_64* rng) const;
  // The noise's standard deviation at true depth d. Metres.
  double NoiseStddev(double depth) const { return constant_ + per_m2_ * depth * depth; }

 private:
  // Standard normal values, drawn once (fixed seed) and scaled to mean 0 and variance 1: a
  // pixel's noise is one of them at a 16-bit index, four pixels per 64-bit draw, so that the
  // noise costs a few nanoseconds a pixel instead of a normal draw's tens (the profile's
  // target: at most 10 % more per step, cfsnav-bench-env).
  static constexpr int kNormalTableBits = 16;
  std::vector<float> normal_table_;
  double min_range_, max_range_, constant_, per_m2_, invalid_fraction_;
  bool ideal_;
};

class InputNoise {
 public:
  explicit InputNoise(const config::RealismConfig& realism);
  bool ideal() const { return ideal_; }
  // goal: body frame (x forward, y left, z up); velocity: the observation's three components,
  // `third_is_speed` when its third is a speed (LATERAL) rather than a yaw rate.
  void Perturb(Eigen::Vector3d* goal, Eigen::Vector3d* velocity, bool third_is_speed, std::mt19937_64* rng) const;

 private:
  double goal_horizontal_, goal_vertical_, velocity_, yaw_rate_;
  bool ideal_;
};

}  // namespace cfsnav::actor::env
