// cfsnav-scene: look at a scenario before training or evaluating in it. Writes PNGs to --out:
// top.png, front.png, side.png, perspective.png (arena, background, obstacles, starts and
// goals) and depth.png (every UAV's first depth image, near is bright). With --stats N, prints
// instead what each of the four scenes puts in front of a UAV over N seeded poses
// (actor/env/scene_stats.h).
//   build/bin/cfsnav-scene --config C [--scenario NAME] [--episode-seed N] --out DIR
//   build/bin/cfsnav-scene --config C --stats N
#include <filesystem>

#include <spdlog/spdlog.h>

#include "actor/env/render/cameras_for_config.h"
#include "actor/env/scenario.h"
#include "actor/env/scene_stats.h"
#include "actor/env/scene_view.h"
#include "actor/env/swarm_env.h"
#include "common/config/config_cli.h"
#include "common/config/config_validate.h"

int main(int argc, char** argv) {
  using namespace cfsnav;
  FlagParser flags("cfsnav-scene", "Draw a scenario's arena, obstacles, starts, goals and depth images as PNG.");
  CommonFlags common;
  AddCommonFlags(&flags, &common);
  std::string scenario, out_dir;
  std::optional<int64_t> episode_seed, stats;
  flags.AddString("scenario", &scenario,
                  "scene[/shape:count...][/random|circle|circle_jitter|disc][/uavs:N][/realism:NAME] "
                  "(actor/env/scenario.h; default: the config's env)");
  flags.AddString("out", &out_dir, "output directory (created)");
  flags.AddInt("episode-seed", &episode_seed, {}, "episode seed (default: the config's seed)");
  flags.AddInt("stats", &stats, {1, 1000000}, "print what every scene puts in front of a UAV over N poses");
  MainSpec spec{
      "scene", &flags, &common, nullptr, [&](const config::Config& loaded) -> Status {
        if (stats) {
          std::printf("%s\n", actor::env::SceneStats::Header().c_str());
          for (const char* scene : {"playground", "grassland", "snow_mountain", "forest"}) {
            config::Config cfg = loaded;
            CFSNAV_RETURN_IF_ERROR(actor::env::ApplyScenario(scene, &cfg));
            CFSNAV_ASSIGN_OR_RETURN(const auto s, actor::env::MeasureScene(cfg, static_cast<int>(*stats),
                                                                           actor::env::render::CamerasForConfig(cfg)));
            std::printf("%s\n", s.Row(scene).c_str());
            std::fflush(stdout);
          }
          return Status::Ok();
        }
        if (out_dir.empty()) return InvalidArgument("--out is required");
        config::Config cfg = loaded;
        if (!scenario.empty()) {
          CFSNAV_RETURN_IF_ERROR(actor::env::ApplyScenario(scenario, &cfg));
          CFSNAV_RETURN_IF_ERROR(Validate(cfg).WithContext("--scenario " + scenario));
        }
        std::error_code ec;
        std::filesystem::create_directories(out_dir, ec);
        if (ec) return InvalidArgument("--out = \"" + out_dir + "\": " + ec.message());
        CFSNAV_ASSIGN_OR_RETURN(
            auto env, actor::env::SwarmEnv::Create(cfg, cfg.seed(), actor::env::render::CamerasForConfig(cfg)));
        CFSNAV_RETURN_IF_ERROR(env->Reset(episode_seed ? static_cast<uint64_t>(*episode_seed) : cfg.seed()));
        actor::env::SceneDrawing drawing;
        drawing.arena = env->spec().arena;
        drawing.background = env->spec().background;
        drawing.obstacles = env->obstacles();
        drawing.starts = env->starts();
        drawing.goals = env->goals();
        for (actor::env::View view : actor::env::kAllViews) {
          CFSNAV_RETURN_IF_ERROR(
              actor::env::WriteSceneView(drawing, view, out_dir + "/" + actor::env::ViewName(view) + ".png"));
        }
        // The newest frame of each UAV's stack.
        const std::size_t pixels = env->spec().observation.Pixels();
        const int k = env->spec().observation.frames;
        std::vector<float> newest;
        for (int i = 0; i < env->num_uavs(); ++i) {
          const float* f = &env->frames()[(i * k + k - 1) * pixels];
          newest.insert(newest.end(), f, f + pixels);
        }
        CFSNAV_RETURN_IF_ERROR(
            actor::env::WriteDepthGrid(newest, env->num_uavs(), env->spec().camera, out_dir + "/depth.png"));
        spdlog::info("wrote top.png, front.png, side.png, depth.png to {} ({} UAVs, {} obstacles)", out_dir,
                     env->num_uavs(), env->obstacles().size());
        return Status::Ok();
      }};
  return RunMain(spec, argc, argv);
}
