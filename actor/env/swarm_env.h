// One swarm of N UAVs in one world: what every actor process and every evaluation episode
// runs.
//
//   config --> SwarmSpec (immutable: scene background and terrain, limits, camera, reward,
//     sub-steps)
//   Reset(seed): starts/goals (above the local ground, env.scenery.clearance_m from scenery),
//     obstacles, and a reachability check (every goal reachable from its start with 0.3 m
//     beyond the UAV's radius, reachability.h); a draw that fails is redrawn whole, up to
//     kResetDraws times --> BulletWorld statics, UAV states
//   Step(actions [N,3] in [-1,1]):
//     each UAV's command issued to its CommandSchedule (realism.h: decision phase, latency,
//     command noise; in a lockstep world it takes effect at once)
//     per sub-step (physics_rate_hz): the command in effect, first-order velocity response
//     (uav_dynamics.h, the config's action mode), move, Bullet contacts
//     (UAV, obstacle, scenery, ground) and the volume's bounds (the walls, and the ceiling
//     arena_z above the local ground): each ends the UAV with that outcome
//     then arrival (goal_radius), depth cameras (EGL or ray cast, camera.samples_per_pixel rays
//     per pixel side), reward (the collision reward for any of those failures; d_min from
//     hazard_depth.h on the true image), the depth sensor's report and the noisy goal and
//     velocity inputs (realism.h) into the observation, frame stacks, time-out at
//     max_episode_steps; a finished UAV is frozen in place or removed (env.after_terminal)
//
// Same seeds, same episode, bit for bit. Not thread-safe: one SwarmEnv per thread.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include "actor/env/bullet_world.h"
#include "actor/env/depth_cameras.h"
#include "actor/env/episode_metrics.h"
#include "actor/env/geometry.h"
#include "actor/env/hazard_depth.h"
#include "actor/env/reachability.h"
#include "actor/env/realism.h"
#include "actor/env/scenes/scene.h"
#include "actor/env/uav_dynamics.h"
#include "common/obs/camera_model.h"
#include "common/obs/observation_spec.h"
#include "common/util/status.h"
#include "common/util/time_profile.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

// Built once from the config and a world seed (the scenery); shared by every episode.
struct SwarmSpec {
  config::EnvConfig env;
  config::RewardConfig reward;
  config::RealismConfig realism;
  ArenaSize arena;
  obs::UavLimits limits;
  double uav_radius = 0.25;
  obs::CameraModel camera;
  obs::ObservationSpec observation;        // the frames stacked into each UAV's observation
  int substeps = 20;                       // physics steps per action
  double dt = 0.01;                        // seconds per physics step
  Geometry background;                     // ground, terrain, scenery
  std::shared_ptr<const Terrain> terrain;  // of the background (flat when it has none)
  Geometry scenery;                        // the background's kScenery primitives

  static SwarmSpec FromConfig(const config::Config& config, uint64_t world_seed);
};

struct StepOutcome {
  std::vector<float> reward;          // per UAV (0 for UAVs already finished)
  std::vector<char> was_active;       // the UAV acted this step (a transition exists)
  std::vector<char> arrived, failed;  // terminal, this step: arrival; a collision, ground or bounds
  std::vector<char> truncated;        // hit the step limit this step, not terminal
  std::vector<Outcome> outcome;       // how it ended this step (kRunning: it did not)
  bool episode_over = false;
};

// Makes the swarm's depth cameras; null means Bullet ray casting (the reference).
using CameraFactory = std::function<Expected<std::unique_ptr<DepthCameras>>(const obs::CameraModel&)>;

// The cameras a swarm renders `camera` with: the factory's (Bullet ray casts of `world` when
// null) at camera.RayModel(), area-sampled down to `camera` when it has several samples per
// pixel (AreaSampledCameras).
Expected<std::unique_ptr<DepthCameras>> MakeCameras(const obs::CameraModel& camera, const CameraFactory& factory,
                                                    const BulletWorld* world);

class SwarmEnv {
 public:
  // Draws of starts, goals and obstacles Reset() tries before it gives up.
  static constexpr int kResetDraws = 200;
  // The reachability check's clearance beyond the UAV's radius. Metres.
  static constexpr double kPathClearance = 0.3;

  static Expected<std::unique_ptr<SwarmEnv>> Create(const config::Config& config, uint64_t world_seed,
                                                    const CameraFactory& cameras = nullptr);

  Status Reset(uint64_t episode_seed);
  // actions: N * 3 values, UAV after UAV; entries of finished UAVs are ignored.
  Expected<StepOutcome> Step(std::span<const float> actions);

  int num_uavs() const { return spec_.env.num_uavs(); }
  const SwarmSpec& spec() const { return spec_; }
  // Stacked normalised depth, [N, k*H*W] (oldest frame first), and [goal in body frame,
  // velocity] [N, 6]: the observation after Reset() or the latest Step().
  const std::vector<float>& frames() const { return frames_; }
  const std::vector<float>& vector_obs() const { return vector_obs_; }
  // The latest true image of each UAV in metres (for rewards, plots and tests); the
  // observation holds what the depth sensor reported of it.
  const std::vector<float>& metric_depth() const { return depth_; }
  const std::vector<UavState>& uavs() const { return uavs_; }
  const std::vector<Eigen::Vector3d>& goals() const { return goals_; }
  const std::vector<Eigen::Vector3d>& starts() const { return starts_; }
  const Geometry& obstacles() const { return obstacles_; }
  const std::vector<UavEpisode>& metrics() const { return metrics_; }
  const std::vector<char>& active() const { return active_; }
  int steps() const { return steps_; }

  // Where Reset() and Step() spent their wall time since Create: the dynamics and Bullet's
  // contacts; the cameras, the sensor model and the frame stacks; hazard depth and rewards;
  // the draws of a reset.
  enum class Part { kPhysics, kCamera, kReward, kReset };
  using Profile = TimeProfile<Part, 4>;
  const Profile& profile() const { return profile_; }

 private:
  explicit SwarmEnv(SwarmSpec spec);
  Status RenderAndObserve(bool reset_stacks);
  // One draw of starts, goals and obstacles; an error when it fails a check (a redraw may pass).
  Status DrawEpisode(std::mt19937_64* rng);
  // Whether a UAV at p has left the flight volume.
  bool OutsideVolume(const Eigen::Vector3d& p) const;

  SwarmSpec spec_;
  std::unique_ptr<BulletWorld> world_;
  std::unique_ptr<DepthCameras> cameras_;
  std::unique_ptr<HazardDepth> hazard_depth_;
  std::unique_ptr<ReachabilityGrid> scenery_grid_;  // the background's; each episode adds its obstacles
  // Per episode.
  std::unique_ptr<CommandSchedule> schedule_;
  std::unique_ptr<DepthSensor> sensor_;
  std::unique_ptr<InputNoise> input_noise_;
  // Sensor noise; the realism's timing and input noise, apart so that a lockstep world's
  // draws stay those of before.
  std::mt19937_64 noise_rng_, realism_rng_;
  Geometry obstacles_;
  std::vector<Eigen::Vector3d> starts_, goals_;
  std::vector<double> yaws_;
  std::vector<UavState> uavs_;
  std::vector<char> active_, visible_;
  std::vector<UavEpisode> metrics_;
  int steps_ = 0;
  Profile profile_;
  // Observation buffers, re-used across steps.
  std::vector<float> depth_, reported_, frames_, vector_obs_;
  std::vector<CameraPose> poses_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<double> headings_;
};

}  // namespace cfsnav::actor::env
