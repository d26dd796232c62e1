// Evaluation of a policy on one scenario: M episodes with fixed seeds and the deterministic
// policy (the mean action; or, `stochastic`, actions sampled as in training), spread over
// worker processes.
//
//   EvaluateScenario(request):
//     config = request.config with the scenario applied (actor/env/scenario.h)
//     fork `jobs` workers (each: its own SwarmEnv, depth cameras and policy copy; episode e
//       goes to worker e % jobs, seeded seed * 1000003 + e, the world seeded by `seed`)
//     --> per episode, over a pipe: every UAV's episode metrics, start, goal and positions
//     --> the summary of the paper's metrics over all UAVs of all episodes, and for the first
//         `record_episodes` the scene (obstacles, background) to draw the flights in
//     (each worker writes the first `record_observations` episodes' observations itself)
//
// Workers are processes, not threads: each holds an EGL context and a Bullet world of its own,
// and the caller's process touches neither. Same request, same numbers, whatever `jobs`.
// Call from one thread; `progress` is called in that thread.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "actor/env/episode_metrics.h"
#include "actor/env/geometry.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::actor::eval {

struct EvalRequest {
  config::Config config;      // the training config (network, camera, env defaults)
  std::string scenario;       // actor/env/scenario.h name, e.g. "forest/cylinder:4/circle/uavs:10"
  std::vector<float> policy;  // flat, broadcast order
  uint64_t fingerprint = 0;
  int episodes = 20;
  uint64_t seed = 1;
  int jobs = 1;
  int record_episodes = 0;   // episodes whose trajectories are kept (the first ones)
  bool stochastic = false;   // sample actions (seeded per episode) instead of the mean action
  int64_t learner_step = 0;  // the updates behind `policy` (a CFS eps schedule follows them)
  // The first `record_observations` episodes' observations, per step and active UAV, go to
  // <observations_dir>/episode-<e>.obs (common/obs/observation_record.h).
  int record_observations = 0;
  std::string observations_dir;
};

// One UAV's flight in one episode: where it started, where its goal was, and where it was
// at the start and after each step it flew.
struct UavFlight {
  int episode = 0, uav = 0;
  uint64_t episode_seed = 0;
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), goal = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> positions;
};

// One recorded episode: the scene and each UAV's path and outcome.
struct Trajectory {
  int episode = 0;
  config::Config config;  // as the episode ran (scenario applied)
  env::Geometry background, obstacles;
  std::vector<Eigen::Vector3d> starts, goals;
  std::vector<std::vector<Eigen::Vector3d>> paths;  // per UAV
  std::vector<env::Outcome> outcomes;               // per UAV
};

struct ScenarioResult {
  std::string scenario;
  env::MetricsSummary summary;
  std::vector<env::UavEpisode> uavs;  // every UAV of every episode, episode after episode
  std::vector<UavFlight> flights;     // flights[k] is the flight of uavs[k]
  std::vector<Trajectory> trajectories;
  double seconds = 0;
};

// The request's config with its scenario applied (errors name the scenario's part).
Expected<config::Config> ScenarioConfig(const config::Config& base, const std::string& scenario);
// The world a scenario's config makes: its env and its realism (the rest is the checkpoint's).
// Two scenario names with one key are one evaluation ("forest/uavs:8" and
// "forest/uavs:8/lockstep" on a lockstep config are).
std::string ScenarioWorldKey(const config::Config& scenario_config);

// `progress(done, total)` after each finished episode.
Expected<ScenarioResult> EvaluateScenario(const EvalRequest& request,
                                          const std::function<void(int, int)>& progress = nullptr);

}  // namespace cfsnav::actor::eval
