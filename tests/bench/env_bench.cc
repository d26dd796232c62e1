// cfsnav-bench-env: the simulator on one thread. UAV-steps/s (physics + depth cameras + reward)
// for 8 and 14 UAVs at 64x64 and 84x84, in the playground and in every test scene (grassland,
// snow mountain, forest: their scenery and terrain) with 4 obstacles, with EGL rendering (the
// baseline), Embree ray casting and the Bullet ray-cast cameras in the same run; and the
// cameras alone (frames/s). Prints the Embree / EGL ratios with issue 33's targets (at least
// 3x in the test scenes, no slower in the playground). Then the world beyond lockstep
// (issue 31): a step in the forest with 8 UAVs at 48 and 84 px under the realism profile
// configs/realism/airsim_ros.pbtxt and with 4 x 4 rays per pixel (camera.samples_per_pixel),
// each against the lockstep step of the same run; the profile's target is at most 10 % more
// per step.
//   build/bin/cfsnav-bench-env [--smoke] [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <cctype>
#include <cstdio>
#include <iostream>
#include <random>

#include "actor/env/render/cameras_for_config.h"
#include "actor/env/swarm_env.h"
#include "common/config/config_loader.h"
#include "common/util/flags.h"
#include "common/util/memory.h"
#include "tests/bench/bench_support.h"

namespace {

using namespace cfsnav;

struct Case {
  config::CameraConfig::Backend backend;
  config::EnvConfig::Scene scene;
  int uavs;
  int size;
  int samples = 1;       // camera.samples_per_pixel
  bool profile = false;  // realism: configs/realism/airsim_ros.pbtxt
  bool obstacles() const { return scene != config::EnvConfig::PLAYGROUND; }
  std::string SceneName() const {
    std::string name = config::EnvConfig::Scene_Name(scene);
    for (char& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return name;
  }
  std::string Name(const char* what) const {
    // The variant is part of the first segment: names are matched by prefix.
    std::string camera = config::CameraConfig::Backend_Name(backend);
    for (char& ch : camera) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return std::string(what) + (samples > 1 ? "+area" + std::to_string(samples) : "") + (profile ? "+airsim_ros" : "") +
           "/" + camera + "/" + SceneName() + (obstacles() ? "4" : "") + "/" + std::to_string(uavs) + "uav/" +
           std::to_string(size) + "px";
  }
};

config::Config ConfigFor(const Case& c) {
  config::Config cfg;
  cfg.mutable_env()->set_num_uavs(c.uavs);
  cfg.mutable_env()->set_scene(c.scene);
  if (c.obstacles()) {
    auto* o = cfg.mutable_env()->add_obstacles();
    o->set_shape(config::ObstacleSpec::CYLINDER);
    o->set_count(4);
  }
  cfg.mutable_camera()->set_width(c.size);
  cfg.mutable_camera()->set_height(c.size);
  cfg.mutable_camera()->set_backend(c.backend);
  cfg.mutable_camera()->set_samples_per_pixel(c.samples);
  return cfg;
}

void BM_Step(benchmark::State& state, Case c) {
  config::Config cfg = ConfigFor(c);
  if (c.profile) {
    if (Status s = LoadTextProtoFile("configs/realism/airsim_ros.pbtxt", "realism profile", cfg.mutable_realism());
        !s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
  }
  auto env = actor::env::SwarmEnv::Create(cfg, 1, actor::env::render::CamerasForConfig(cfg));
  if (!env.ok() || !(*env)->Reset(1).ok()) {
    state.SkipWithError(env.ok() ? "reset failed" : env.status().message().c_str());
    return;
  }
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> actions(3 * static_cast<std::size_t>(c.uavs));
  uint64_t episode = 1, uav_steps = 0;
  for (auto _ : state) {
    for (float& a : actions) a = u(rng);
    auto out = (*env)->Step(actions);
    if (!out.ok()) {
      state.SkipWithError(out.status().message().c_str());
      return;
    }
    for (char a : out->was_active) uav_steps += a;
    if (out->episode_over && !(*env)->Reset(++episode).ok()) {
      state.SkipWithError("reset failed");
      return;
    }
  }
  state.counters["UAV-steps/s"] = benchmark::Counter(static_cast<double>(uav_steps), benchmark::Counter::kIsRate);
}

void BM_Render(benchmark::State& state, Case c) {
  const config::Config cfg = ConfigFor(c);
  // The cameras of a freshly reset swarm, rendered again and again.
  auto env = actor::env::SwarmEnv::Create(cfg, 1);
  if (!env.ok() || !(*env)->Reset(1).ok()) {
    state.SkipWithError("set-up failed");
    return;
  }
  std::unique_ptr<actor::env::DepthCameras> cameras;
  std::unique_ptr<actor::env::BulletWorld> world;
  actor::env::Geometry statics = (*env)->spec().background;
  statics.insert(statics.end(), (*env)->obstacles().begin(), (*env)->obstacles().end());
  if (c.backend != config::CameraConfig::RAYCAST) {
    auto made = actor::env::render::CamerasForConfig(cfg)((*env)->spec().camera);
    if (!made.ok()) {
      state.SkipWithError(made.status().message().c_str());
      return;
    }
    cameras = std::move(*made);
    (void)cameras->SetStatics(statics);
  } else {
    world = std::make_unique<actor::env::BulletWorld>(statics, c.uavs, cfg.uav().collision_radius());
    for (int i = 0; i < c.uavs; ++i) world->SetUavPose(i, (*env)->uavs()[i].position, (*env)->uavs()[i].yaw);
    cameras = std::make_unique<actor::env::RayCastCameras>(world.get(), (*env)->spec().camera);
  }
  std::vector<actor::env::CameraPose> poses;
  std::vector<Eigen::Vector3d> positions;
  for (int i = 0; i < c.uavs; ++i) {
    poses.push_back({(*env)->uavs()[i].position, (*env)->uavs()[i].yaw, i});
    positions.push_back((*env)->uavs()[i].position);
  }
  const std::vector<char> visible(c.uavs, 1);
  std::vector<float> out(static_cast<std::size_t>(c.uavs) * c.size * c.size);
  for (auto _ : state) {
    if (!cameras->Render({poses, positions, visible, cfg.uav().collision_radius()}, out).ok()) {
      state.SkipWithError("render failed");
      return;
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * c.uavs, benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  KeepFreedMemory();
  FlagParser flags("cfsnav-bench-env", "Simulator UAV-steps/s and camera frames/s: EGL, Embree, Bullet ray casts.");
  bool smoke = false;
  flags.AddBool("smoke", &smoke, "one small case, briefly, to check that it runs");
  bench::SplitArgs args = bench::SplitBenchmarkFlags(argc, argv);
  if (Status s = flags.Parse(args.ours); !s.ok() || flags.help_requested()) {
    std::cerr << (s.ok() ? flags.Usage() : s.message() + "\n");
    return s.ok() ? 0 : 2;
  }
  std::vector<Case> cases;
  for (const auto scene : {config::EnvConfig::PLAYGROUND, config::EnvConfig::GRASSLAND,
                           config::EnvConfig::SNOW_MOUNTAIN, config::EnvConfig::FOREST}) {
    for (const int uavs : {8, 14}) {
      for (const int size : {64, 84}) {
        if (smoke && (uavs != 8 || size != 64 || scene != config::EnvConfig::FOREST)) continue;
        for (const auto backend :
             {config::CameraConfig::EGL, config::CameraConfig::EMBREE, config::CameraConfig::RAYCAST}) {
          cases.push_back({backend, scene, uavs, size});
        }
      }
    }
  }
  // The world beyond lockstep: each variant beside its lockstep step.
  std::vector<Case> lockstep, variants;
  for (const int size : {48, 84}) {
    if (smoke && size != 48) continue;
    const Case base{config::CameraConfig::EGL, config::EnvConfig::FOREST, 8, size};
    Case profile = base, area = base;
    profile.profile = true;
    area.samples = 4;
    lockstep.push_back(base);
    variants.push_back(profile);
    variants.push_back(area);
  }
  const double min_time = smoke ? 0.05 : 0.5;
  for (const Case& c : lockstep) {
    benchmark::RegisterBenchmark(c.Name("step").c_str(), BM_Step, c)
        ->MinTime(min_time)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  for (const Case& c : variants) {
    benchmark::RegisterBenchmark(c.Name("step").c_str(), BM_Step, c)
        ->MinTime(min_time)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  for (const Case& c : cases) {
    benchmark::RegisterBenchmark(c.Name("step").c_str(), BM_Step, c)
        ->MinTime(min_time)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(c.Name("render").c_str(), BM_Render, c)
        ->MinTime(min_time)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  int bench_argc = static_cast<int>(args.theirs.size());
  benchmark::Initialize(&bench_argc, args.theirs.data());
  bench::CapturingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  std::printf("\n== summary (one thread; LP_NUM_THREADS=0): UAV-steps/s, and camera frames/s alone\n");
  std::printf(
      "| scene | UAVs | px | steps EGL | Embree | ray cast | Embree / EGL | target | frames EGL | Embree | ray cast "
      "| Embree / EGL |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    if (c.backend != config::CameraConfig::EGL) continue;
    Case embree = c, rc = c;
    embree.backend = config::CameraConfig::EMBREE;
    rc.backend = config::CameraConfig::RAYCAST;
    const auto step = [&](const Case& k) { return reporter.Counter(k.Name("step") + "/", "UAV-steps/s"); };
    const auto frames = [&](const Case& k) { return reporter.Counter(k.Name("render") + "/", "frames/s"); };
    const double se = step(c), sm = step(embree), sr = step(rc), fe = frames(c), fm = frames(embree), fr = frames(rc);
    if (se == 0 && fe == 0) continue;  // filtered out
    // Issue 33: at least 3x in the test scenes, no slower in the playground.
    const double target = c.obstacles() ? 3.0 : 1.0;
    const double ratio = se > 0 ? sm / se : 0.0;
    std::printf("| %s%s | %d | %d | %.0f | %.0f | %.0f | %.2fx | >= %.0fx%s | %.0f | %.0f | %.0f | %.2fx |\n",
                c.SceneName().c_str(), c.obstacles() ? ", 4 obstacles" : "", c.uavs, c.size, se, sm, sr, ratio, target,
                ratio >= target ? " met" : " NOT met", fe, fm, fr, fe > 0 ? fm / fe : 0.0);
  }
  std::printf(
      "\n== the world beyond lockstep: forest, 8 UAVs, EGL; time per step against lockstep (the profile's "
      "target: at most +10 %%)\n| px | variant | UAV-steps/s | lockstep | time per step |\n|---|---|---|---|---|\n");
  for (const Case& v : variants) {
    Case base = v;
    base.samples = 1;
    base.profile = false;
    const double sv = reporter.Counter(v.Name("step") + "/", "UAV-steps/s"),
                 sb = reporter.Counter(base.Name("step") + "/", "UAV-steps/s");
    if (sv == 0 || sb == 0) continue;  // filtered out
    const double extra = sb / sv - 1;
    std::printf("| %d | %s | %.0f | %.0f | %+.1f %%%s |\n", v.size,
                v.profile ? "realism profile airsim_ros" : "4 x 4 rays per pixel", sv, sb, 100 * extra,
                v.profile ? (extra <= 0.10 ? " (target met)" : " (target NOT met)") : "");
  }
  return 0;
}
