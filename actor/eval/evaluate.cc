#include "actor/eval/evaluate.h"

#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>

#include "actor/env/render/cameras_for_config.h"
#include "actor/env/scenario.h"
#include "actor/env/swarm_env.h"
#include "common/nn/tensor.h"
#include "common/obs/action_command.h"
#include "common/obs/camera_model.h"
#include "common/obs/observation_record.h"
#include "common/obs/observation_spec.h"
#include "common/policy/policy.h"
#include "common/policy/policy_spec.h"
#include "common/util/atomic_file.h"
#include "common/util/subprocess.h"

namespace cfsnav::actor::eval {
namespace {

uint64_t EpisodeSeed(uint64_t seed, int episode) { return seed * 1000003ULL + static_cast<uint64_t>(episode); }

// The worker's side of the pipe, one line a record (numbers as %.17g: they round-trip, so
// episodes.jsonl recomputes every aggregate exactly):
//   P episode uav x y z          (a UAV's position at the start and after each of its steps)
//   E episode uav outcome path_length straight_line flight_time sx sy sz gx gy gz
//   D episode                    (the episode is complete)
//   X message                    (the worker failed)
class Pipe {
 public:
  explicit Pipe(int fd) : out_(fdopen(fd, "w")) {}
  ~Pipe() {
    if (out_ != nullptr) std::fclose(out_);
  }
  template <typename... Args>
  void Line(const char* format, Args... args) {
    std::fprintf(out_, format, args...);
  }
  void Flush() { std::fflush(out_); }

 private:
  std::FILE* out_;
};

// Appends the observation every active UAV acted on at `step`, in metres, and its command.
void Record(const env::SwarmEnv& env, const obs::CameraModel& camera, const std::vector<float>& actions, int step,
            obs::Recording* recording) {
  const int n = env.num_uavs();
  const std::size_t depth = env.frames().size() / static_cast<std::size_t>(n);
  for (int i = 0; i < n; ++i) {
    if (!env.active()[i]) continue;
    obs::RecordedStep s;
    s.step = step;
    s.uav = i;
    s.depth_m.resize(depth);
    for (std::size_t k = 0; k < depth; ++k)
      s.depth_m[k] = static_cast<float>(camera.Metric(env.frames()[i * depth + k]));
    for (int k = 0; k < 3; ++k) {
      s.goal[k] = env.vector_obs()[i * obs::kVectorObsDim + k];
      s.velocity[k] = env.vector_obs()[i * obs::kVectorObsDim + 3 + k];
    }
    const Eigen::Vector3d command = obs::CommandFromAction(
        env.spec().limits,
        {actions[i * obs::kActionDim], actions[i * obs::kActionDim + 1], actions[i * obs::kActionDim + 2]});
    for (int k = 0; k < 3; ++k) s.command[k] = static_cast<float>(command[k]);
    recording->steps.push_back(std::move(s));
  }
}

Status RunWorker(const EvalRequest& r, const config::Config& cfg, int worker, Pipe* pipe) {
  // As an actor's inference: the workers are the parallelism. Eigen's default (OpenMP on every
  // core) in each of `jobs` workers oversubscribes the cores, and beside a training its
  // threads spin at each product's barrier: a validation took minutes instead of seconds.
  nn::SetThreads(cfg.actor().num_threads());
  CFSNAV_ASSIGN_OR_RETURN(auto env, env::SwarmEnv::Create(cfg, r.seed, env::render::CamerasForConfig(cfg)));
  policy::Policy policy(policy::ActorPolicySpec(cfg));  // EvaluateScenario said any fallback before the fork
  CFSNAV_RETURN_IF_ERROR(policy.LoadFlat(r.policy, r.fingerprint, r.learner_step));
  const int n = env->num_uavs();
  std::mt19937_64 action_rng;  // drawn from only by a stochastic evaluation
  std::vector<float> actions;
  const obs::CameraModel camera = obs::CameraModel::FromConfig(cfg.camera());
  for (int e = worker; e < r.episodes; e += r.jobs) {
    CFSNAV_RETURN_IF_ERROR(env->Reset(EpisodeSeed(r.seed, e)));
    const bool recorded = e < r.record_observations;
    obs::Recording recording;
    recording.header = {.frames = obs::ObservationSpec::FromConfig(cfg.camera()).frames,
                        .height = camera.height,
                        .width = camera.width,
                        .episode = e,
                        .episode_seed = EpisodeSeed(r.seed, e),
                        .horizontal_fov_deg = cfg.camera().horizontal_fov_deg(),
                        .min_range = camera.min_range,
                        .max_range = camera.max_range};
    int step = 0;
    action_rng.seed(EpisodeSeed(r.seed, e) ^ 0xac7105eedULL);  // per episode: the same whatever `jobs`
    const auto position = [&](int i) {
      const Eigen::Vector3d& p = env->uavs()[i].position;
      pipe->Line("P %d %d %.17g %.17g %.17g\n", e, i, p.x(), p.y(), p.z());
    };
    for (int i = 0; i < n; ++i) position(i);
    bool over = false;
    while (!over) {
      policy.ActOnSwarm(env->frames(), env->vector_obs(), n, !r.stochastic, &action_rng, &actions);
      if (recorded) Record(*env, camera, actions, step, &recording);
      ++step;
      CFSNAV_ASSIGN_OR_RETURN(const env::StepOutcome out, env->Step(actions));
      for (int i = 0; i < n; ++i) {
        if (out.was_active[i]) position(i);
      }
      over = out.episode_over;
    }
    for (int i = 0; i < n; ++i) {
      const env::UavEpisode& m = env->metrics()[i];
      const Eigen::Vector3d &s = env->starts()[i], &g = env->goals()[i];
      pipe->Line("E %d %d %s %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", e, i,
                 env::OutcomeName(m.outcome), m.path_length, m.straight_line, m.flight_time, s.x(), s.y(), s.z(), g.x(),
                 g.y(), g.z());
    }
    if (recorded) {
      const std::string file =
          (std::filesystem::path(r.observations_dir) / ("episode-" + std::to_string(e) + ".obs")).string();
      CFSNAV_RETURN_IF_ERROR(WriteFileAtomically(file, obs::RecordingBytes(recording)));
    }
    pipe->Line("D %d\n", e);
    pipe->Flush();
  }
  return Status::Ok();
}

struct Collected {
  std::map<int, std::vector<env::UavEpisode>> episodes;  // by episode
  std::map<int, std::vector<UavFlight>> flights;         // by episode
  int done = 0;
  std::string error;
};

void Parse(const std::string& line, int uavs, Collected* c) {
  std::istringstream in(line);
  char kind = 0;
  int e = 0, i = 0;
  in >> kind;
  if (kind == 'X') {
    c->error = line.substr(2);
    return;
  }
  in >> e;
  if (kind == 'D') {
    ++c->done;
    return;
  }
  in >> i;
  if (i < 0 || i >= uavs) return;
  auto& flights = c->flights[e];
  flights.resize(static_cast<std::size_t>(uavs));
  UavFlight& f = flights[static_cast<std::size_t>(i)];
  if (kind == 'E') {
    std::string outcome;
    env::UavEpisode m;
    m.episode = e;
    in >> outcome >> m.path_length >> m.straight_line >> m.flight_time >> f.start.x() >> f.start.y() >> f.start.z() >>
        f.goal.x() >> f.goal.y() >> f.goal.z();
    const auto parsed = env::ParseOutcome(outcome);
    if (!parsed.ok() || !in) {
      c->error = "unreadable episode record \"" + line + "\"";
      return;
    }
    m.outcome = *parsed;
    auto& list = c->episodes[e];
    list.resize(static_cast<std::size_t>(uavs));
    list[static_cast<std::size_t>(i)] = m;
  } else if (kind == 'P') {
    Eigen::Vector3d p;
    in >> p.x() >> p.y() >> p.z();
    f.positions.push_back(p);
  }
}

}  // namespace

Expected<config::Config> ScenarioConfig(const config::Config& base, const std::string& scenario) {
  config::Config cfg = base;
  CFSNAV_RETURN_IF_ERROR(env::ApplyScenario(scenario, &cfg));
  return cfg;
}

std::string ScenarioWorldKey(const config::Config& c) {
  return c.env().SerializeAsString() + c.realism().SerializeAsString();
}

Expected<ScenarioResult> EvaluateScenario(const EvalRequest& r, const std::function<void(int, int)>& progress) {
  if (r.episodes < 1) return InvalidArgument("episodes = " + std::to_string(r.episodes) + ": must be at least 1");
  if (r.jobs < 1) return InvalidArgument("jobs = " + std::to_string(r.jobs) + ": must be at least 1");
  CFSNAV_ASSIGN_OR_RETURN(const config::Config cfg, ScenarioConfig(r.config, r.scenario));
  {
    policy::Policy check(policy::PolicySpecFromConfig(cfg));
    if (check.fingerprint() != r.fingerprint || check.Parameters().empty()) {
      return InvalidArgument("the checkpoint's policy (architecture fingerprint " + std::to_string(r.fingerprint) +
                             ") does not match the config's network (" + std::to_string(check.fingerprint()) +
                             "): evaluate with the config it was trained with");
    }
  }
  policy::ResolvePrecision(cfg.actor().precision(), "actor.precision");  // said here once, not by each worker
  const auto started = std::chrono::steady_clock::now();
  const int jobs = std::min(r.jobs, r.episodes);
  std::vector<Subprocess> workers;
  for (int w = 0; w < jobs; ++w) {
    CFSNAV_ASSIGN_OR_RETURN(Subprocess worker, Subprocess::Fork([&](int pipe_fd) {
                              Pipe pipe(pipe_fd);
                              const Status s = RunWorker(r, cfg, w, &pipe);
                              if (!s.ok()) pipe.Line("X %s\n", s.message().c_str());
                              pipe.Flush();
                              return s.ok() ? 0 : 1;
                            }));
    workers.push_back(std::move(worker));
  }
  Collected c;
  std::vector<Subprocess*> reading;
  for (Subprocess& w : workers) reading.push_back(&w);
  std::vector<std::string> lines;
  while (!reading.empty()) {
    WaitForOutput(reading, std::chrono::milliseconds(1000));
    for (auto it = reading.begin(); it != reading.end();) {
      lines.clear();
      const bool open = (*it)->ReadLines(&lines);
      for (const std::string& line : lines) {
        const int before = c.done;
        Parse(line, cfg.env().num_uavs(), &c);
        if (c.done != before && progress) progress(c.done, r.episodes);
      }
      it = open ? it + 1 : reading.erase(it);
    }
  }
  int failed = 0;
  for (Subprocess& w : workers) {
    auto exit = w.Wait(std::chrono::minutes(1));  // its output closed: it is exiting
    if (!exit.ok()) {
      w.Signal(SIGKILL);
      exit = w.Wait(std::chrono::minutes(1));
    }
    if (!exit.ok() || !exit->clean()) ++failed;
  }
  if (!c.error.empty()) return Internal("evaluation worker: " + c.error);
  if (failed > 0 || c.done != r.episodes || static_cast<int>(c.episodes.size()) != r.episodes) {
    return Internal(std::to_string(failed) + " evaluation worker(s) died; " + std::to_string(c.done) + " of " +
                    std::to_string(r.episodes) + " episodes finished");
  }
  ScenarioResult result;
  result.scenario = r.scenario;
  for (auto& [e, uavs] : c.episodes) {
    result.uavs.insert(result.uavs.end(), uavs.begin(), uavs.end());
    for (std::size_t i = 0; i < uavs.size(); ++i) {
      UavFlight& f = c.flights[e][i];
      f.episode = e;
      f.episode_seed = EpisodeSeed(r.seed, e);
      f.uav = static_cast<int>(i);
      result.flights.push_back(std::move(f));
    }
  }
  result.summary = env::Summarise(result.uavs);
  // The recorded episodes' scenes, rebuilt here from the same seeds (ray-cast cameras: no EGL
  // in this process).
  if (r.record_episodes > 0) {
    config::Config scene_cfg = cfg;
    scene_cfg.mutable_camera()->set_backend(config::CameraConfig::RAYCAST);
    CFSNAV_ASSIGN_OR_RETURN(auto env, env::SwarmEnv::Create(scene_cfg, r.seed));
    const int n = cfg.env().num_uavs();
    for (int e = 0; e < std::min(r.record_episodes, r.episodes); ++e) {
      CFSNAV_RETURN_IF_ERROR(env->Reset(EpisodeSeed(r.seed, e)));
      Trajectory t;
      t.episode = e;
      t.config = cfg;
      t.background = env->spec().background;
      t.obstacles = env->obstacles();
      for (int i = 0; i < n; ++i) {
        const UavFlight& f = result.flights[static_cast<std::size_t>(e) * n + i];
        t.starts.push_back(f.start);
        t.goals.push_back(f.goal);
        t.paths.push_back(f.positions);
        t.outcomes.push_back(result.uavs[static_cast<std::size_t>(e) * n + i].outcome);
      }
      result.trajectories.push_back(std::move(t));
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace cfsnav::actor::eval
