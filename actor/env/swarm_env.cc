#include "actor/env/swarm_env.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "actor/env/init/initialisation.h"
#include "actor/env/obstacles/obstacles.h"
#include "actor/env/reachability.h"
#include "actor/env/reward.h"

namespace cfsnav::actor::env {
namespace {

Outcome OutcomeOf(ContactKind kind) {
  switch (kind) {
    case ContactKind::kUav:
      return Outcome::kUavCollision;
    case ContactKind::kObstacle:
      return Outcome::kObstacleCollision;
    case ContactKind::kScenery:
      return Outcome::kSceneryCollision;
    case ContactKind::kGround:
      return Outcome::kGroundContact;
  }
  return Outcome::kObstacleCollision;
}

}  // namespace

SwarmSpec SwarmSpec::FromConfig(const config::Config& c, uint64_t world_seed) {
  SwarmSpec s;
  s.env = c.env();
  s.reward = c.reward();
  s.realism = c.realism();
  s.arena = {c.env().arena_x(), c.env().arena_y(), c.env().arena_z()};
  s.limits = obs::UavLimits::FromConfig(c.uav());
  s.uav_radius = c.uav().collision_radius();
  s.camera = obs::CameraModel::FromConfig(c.camera());
  s.observation = obs::ObservationSpec::FromConfig(c.camera());
  s.substeps = static_cast<int>(std::lround(c.env().action_period_s() * c.env().physics_rate_hz()));
  s.dt = 1.0 / c.env().physics_rate_hz();
  s.background = MakeScene(c.env().scene())->Background(s.arena, c.env().scenery(), world_seed);
  s.terrain = TerrainOf(s.background);
  for (const Primitive& p : s.background) {
    if (p.role == PrimitiveRole::kScenery) s.scenery.push_back(p);
  }
  return s;
}

Expected<std::unique_ptr<DepthCameras>> MakeCameras(const obs::CameraModel& camera, const CameraFactory& factory,
                                                    const BulletWorld* world) {
  const obs::CameraModel rays = camera.RayModel();
  std::unique_ptr<DepthCameras> out;
  if (factory) {
    CFSNAV_ASSIGN_OR_RETURN(out, factory(rays));
  } else {
    out = std::make_unique<RayCastCameras>(world, rays);
  }
  if (camera.samples_per_pixel > 1) out = std::make_unique<AreaSampledCameras>(std::move(out), camera);
  return out;
}

SwarmEnv::SwarmEnv(SwarmSpec spec) : spec_(std::move(spec)) {}

Expected<std::unique_ptr<SwarmEnv>> SwarmEnv::Create(const config::Config& config, uint64_t world_seed,
                                                     const CameraFactory& cameras) {
  std::unique_ptr<SwarmEnv> env(new SwarmEnv(SwarmSpec::FromConfig(config, world_seed)));
  const int n = env->num_uavs();
  env->world_ = std::make_unique<BulletWorld>(env->spec_.background, n, env->spec_.uav_radius);
  CFSNAV_ASSIGN_OR_RETURN(env->cameras_, MakeCameras(env->spec_.camera, cameras, env->world_.get()));
  env->schedule_ = std::make_unique<CommandSchedule>(env->spec_.realism, config.env().action_period_s());
  env->sensor_ = std::make_unique<DepthSensor>(env->spec_.camera, env->spec_.realism);
  env->input_noise_ = std::make_unique<InputNoise>(env->spec_.realism);
  env->hazard_depth_ = std::make_unique<HazardDepth>(env->spec_.camera, env->spec_.reward.safety_depth());
  env->scenery_grid_ = std::make_unique<ReachabilityGrid>(env->spec_.arena, *env->spec_.terrain, env->spec_.scenery,
                                                          env->spec_.uav_radius, kPathClearance);
  env->depth_.assign(n * env->spec_.observation.Pixels(), 0.0f);
  env->reported_.assign(env->spec_.observation.Pixels(), 0.0f);
  env->frames_.assign(n * env->spec_.observation.StackValues(), 0.0f);
  env->vector_obs_.assign(static_cast<std::size_t>(n) * obs::kVectorObsDim, 0.0f);
  return env;
}

Status SwarmEnv::DrawEpisode(std::mt19937_64* rng) {
  CFSNAV_ASSIGN_OR_RETURN(StartsAndGoals sg, MakeInitialisation(spec_.env.initialisation())
                                                 ->Draw(spec_.env, spec_.arena, *spec_.terrain, spec_.uav_radius, rng));
  const double keep = spec_.env.scenery().clearance_m() + spec_.uav_radius;
  for (const auto* points : {&sg.starts, &sg.goals}) {
    for (const Eigen::Vector3d& p : *points) {
      for (const Primitive& s : spec_.scenery) {
        if (s.ClearanceTo(p) < keep)
          return FailedPrecondition("a start or goal is within env.scenery.clearance_m of scenery");
      }
    }
  }
  CFSNAV_ASSIGN_OR_RETURN(
      obstacles_, PlaceObstacles(spec_.env, spec_.arena, *spec_.terrain, spec_.uav_radius, sg.starts, sg.goals, rng));
  const ReachabilityGrid grid(*scenery_grid_, obstacles_);
  for (std::size_t i = 0; i < sg.starts.size(); ++i) {
    if (!grid.Connected(sg.starts[i], sg.goals[i])) {
      return FailedPrecondition("UAV " + std::to_string(i) + "'s goal is out of reach");
    }
  }
  starts_ = std::move(sg.starts);
  goals_ = std::move(sg.goals);
  yaws_ = std::move(sg.yaws);
  return Status::Ok();
}

bool SwarmEnv::OutsideVolume(const Eigen::Vector3d& p) const {
  const double r = spec_.uav_radius;
  return std::abs(p.x()) > 0.5 * spec_.arena.x - r || std::abs(p.y()) > 0.5 * spec_.arena.y - r ||
         p.z() > spec_.terrain->HeightAt(p.x(), p.y()) + spec_.arena.z - r;
}

Status SwarmEnv::Reset(uint64_t episode_seed) {
  profile_.Skip();
  std::mt19937_64 rng(episode_seed);
  Status drawn = Status::Ok();
  for (int draw = 0; draw < kResetDraws; ++draw) {
    drawn = DrawEpisode(&rng);
    if (drawn.ok()) break;
    // A placement the config cannot satisfy at all is the config's error: say it at once.
    if (drawn.code() == StatusCode::kInvalidArgument) return drawn;
  }
  if (!drawn.ok()) {
    return InvalidArgument("env: no episode after " + std::to_string(kResetDraws) + " draws of starts, goals and " +
                           "obstacles (the last: " + drawn.message() +
                           "); fewer UAVs or obstacles, or a smaller env.scenery.clearance_m or band_density");
  }
  Geometry statics = spec_.background;
  statics.insert(statics.end(), obstacles_.begin(), obstacles_.end());
  CFSNAV_RETURN_IF_ERROR(cameras_->SetStatics(statics));
  world_->SetObstacles(obstacles_);

  const int n = num_uavs();
  uavs_.assign(n, UavState{});
  active_.assign(n, 1);
  visible_.assign(n, 1);
  metrics_.assign(n, UavEpisode{});
  for (int i = 0; i < n; ++i) {
    uavs_[i].position = starts_[i];
    uavs_[i].yaw = yaws_[i];
    metrics_[i].straight_line = (goals_[i] - starts_[i]).norm();
    world_->SetUavEnabled(i, true);
    world_->SetUavActive(i, true);
    world_->SetUavPose(i, starts_[i], yaws_[i]);
  }
  steps_ = 0;
  noise_rng_.seed(episode_seed ^ 0x9e3779b97f4a7c15ull);
  realism_rng_.seed(episode_seed ^ 0x5851f42d4c957f2dull);
  schedule_->Reset(n, &realism_rng_);
  profile_.Lap(Part::kReset);
  const Status observed = RenderAndObserve(true);
  profile_.Lap(Part::kCamera);
  return observed;
}

Status SwarmEnv::RenderAndObserve(bool reset_stacks) {
  const int n = num_uavs();
  const std::size_t pixels = spec_.observation.Pixels();
  // Cameras of the UAVs that need an observation: all at reset, else those that acted this step.
  poses_.clear();
  positions_.clear();
  headings_.clear();
  for (int i = 0; i < n; ++i) {
    positions_.push_back(uavs_[i].position);
    headings_.push_back(uavs_[i].yaw);
  }
  for (int i = 0; i < n; ++i) {
    if (reset_stacks || active_[i]) {  // Step() renders before it retires finished UAVs
      poses_.push_back({uavs_[i].position, uavs_[i].yaw, i});
    }
  }
  // Render into the front of depth_, then move each image to its UAV's slot (back to front,
  // so that nothing is overwritten before it moves).
  const SwarmView view{poses_, positions_, visible_, spec_.uav_radius, headings_};
  CFSNAV_RETURN_IF_ERROR(cameras_->Render(view, std::span<float>(depth_.data(), poses_.size() * pixels)));
  for (std::size_t k = poses_.size(); k-- > 0;) {
    const int i = poses_[k].uav;
    if (static_cast<std::size_t>(i) != k)
      std::memmove(&depth_[i * pixels], &depth_[k * pixels], pixels * sizeof(float));
  }
  const int k = spec_.observation.frames;
  for (const CameraPose& pose : poses_) {
    const int i = pose.uav;
    sensor_->Report(std::span<const float>(&depth_[i * pixels], pixels), reported_, &noise_rng_);
    float* stack = &frames_[i * pixels * k];
    if (!reset_stacks) std::memmove(stack, stack + pixels, (k - 1) * pixels * sizeof(float));
    float* newest = stack + (k - 1) * pixels;
    for (std::size_t p = 0; p < pixels; ++p) newest[p] = spec_.camera.Normalise(reported_[p]);
    if (reset_stacks) {
      for (int f = 0; f + 1 < k; ++f) std::memcpy(stack + f * pixels, newest, pixels * sizeof(float));
    }
    Eigen::Vector3d g = GoalInBodyFrame(uavs_[i], goals_[i]), v = uavs_[i].velocity;
    input_noise_->Perturb(&g, &v, spec_.limits.lateral, &realism_rng_);
    float* vec = &vector_obs_[i * obs::kVectorObsDim];  // goal in the body frame, then velocity
    for (int d = 0; d < 3; ++d) {
      vec[d] = static_cast<float>(g[d]);
      vec[3 + d] = static_cast<float>(v[d]);
    }
  }
  return Status::Ok();
}

Expected<StepOutcome> SwarmEnv::Step(std::span<const float> actions) {
  profile_.Skip();
  const int n = num_uavs();
  if (actions.size() != static_cast<std::size_t>(n) * obs::kActionDim) {
    return InvalidArgument("SwarmEnv::Step: " + std::to_string(actions.size()) + " action values for " +
                           std::to_string(n) + " UAVs (need " + std::to_string(obs::kActionDim) + " each)");
  }
  StepOutcome out;
  out.reward.assign(n, 0.0f);
  out.was_active = active_;
  out.arrived.assign(n, 0);
  out.failed.assign(n, 0);
  out.truncated.assign(n, 0);
  out.outcome.assign(n, Outcome::kRunning);
  if (std::none_of(active_.begin(), active_.end(), [](char a) { return a != 0; })) {
    return FailedPrecondition("SwarmEnv::Step: the episode is over; call Reset()");
  }
  std::vector<double> previous_distance(n, 0.0);
  const double period = spec_.substeps * spec_.dt, now = steps_ * period;
  std::normal_distribution<double> standard_normal(0.0, 1.0);  // command noise, drawn only when asked for
  for (int i = 0; i < n; ++i) {
    if (!active_[i]) continue;
    const float* action = &actions[i * obs::kActionDim];  // forward, climb, yaw rate or lateral speed
    Eigen::Vector3d a(action[0], action[1], action[2]);
    if (!a.allFinite()) return InvalidArgument("SwarmEnv::Step: action of UAV " + std::to_string(i) + " is not finite");
    if (spec_.realism.command_noise() > 0) {
      for (int d = 0; d < 3; ++d) a[d] += spec_.realism.command_noise() * standard_normal(realism_rng_);
    }
    schedule_->Issue(i, now, obs::CommandFromAction(spec_.limits, a), &realism_rng_);
    previous_distance[i] = (uavs_[i].position - goals_[i]).norm();
  }
  const auto fail = [&](int i, Outcome how) {
    out.failed[i] = 1;
    out.outcome[i] = how;
    world_->SetUavActive(i, false);  // it stops here; later contacts are not its own
  };
  for (int sub = 0; sub < spec_.substeps; ++sub) {
    for (int i = 0; i < n; ++i) {
      if (!active_[i] || out.failed[i]) continue;
      const Eigen::Vector3d before = uavs_[i].position;
      StepUav(spec_.limits, schedule_->At(i, now + sub * spec_.dt), spec_.dt, &uavs_[i]);
      metrics_[i].path_length += (uavs_[i].position - before).norm();
      metrics_[i].flight_time += spec_.dt;
      world_->SetUavPose(i, uavs_[i].position, uavs_[i].yaw);
      if (OutsideVolume(uavs_[i].position)) fail(i, Outcome::kLeftVolume);
    }
    for (const Contact& c : world_->DetectContacts()) {
      if (out.failed[c.uav] || !active_[c.uav]) continue;
      fail(c.uav, OutcomeOf(c.kind));
    }
  }
  ++steps_;
  profile_.Lap(Part::kPhysics);
  const std::size_t pixels = spec_.observation.Pixels();
  CFSNAV_RETURN_IF_ERROR(RenderAndObserve(false));
  profile_.Lap(Part::kCamera);
  for (int i = 0; i < n; ++i) {
    if (!active_[i]) continue;
    const double distance = (uavs_[i].position - goals_[i]).norm();
    const double min_depth =
        hazard_depth_->Nearest(uavs_[i].position, uavs_[i].yaw, std::span<const float>(&depth_[i * pixels], pixels),
                               *spec_.terrain, spec_.uav_radius);
    const RewardTerms r = ComputeReward(spec_.reward, spec_.env.goal_radius(),
                                        {previous_distance[i], distance, out.failed[i] != 0, min_depth});
    out.reward[i] = static_cast<float>(r.total());
    out.arrived[i] = r.arrived && !out.failed[i];
    if (out.arrived[i]) out.outcome[i] = Outcome::kArrived;
    if (out.failed[i] || out.arrived[i]) {
      active_[i] = 0;
      metrics_[i].outcome = out.outcome[i];
      if (spec_.env.after_terminal() == config::EnvConfig::REMOVE) {
        world_->SetUavEnabled(i, false);
        visible_[i] = 0;
      } else {
        world_->SetUavActive(i, false);
      }
    } else if (steps_ >= spec_.env.max_episode_steps()) {
      out.truncated[i] = 1;
      out.outcome[i] = metrics_[i].outcome = Outcome::kTimeout;
      active_[i] = 0;
      world_->SetUavActive(i, false);
    }
  }
  out.episode_over = std::none_of(active_.begin(), active_.end(), [](char a) { return a != 0; });
  profile_.Lap(Part::kReward);
  return out;
}

}  // namespace cfsnav::actor::env
