// cfsnav-perception: can UAVs see each other, and does a trained policy react to one?
//   build/bin/cfsnav-perception --config C [--distances 2,4,6] [--placements 16]
//       prints the pixels another UAV covers in the config's depth image at each distance, over
//       heights spread across one pixel (actor/env/uav_coverage.h), beside its pinhole size
//   build/bin/cfsnav-perception --checkpoint RUN_DIR_OR_FILE [--distances ...] [--out DIR]
//       the same for the checkpoint's camera (its training config, --set overrides applied),
//       then the policy's reaction to a UAV ahead at each distance (actor/eval/perception.h),
//       and with --out, approach.png: UAV 0's depth image at each distance (near is bright)
#include <filesystem>

#include "actor/env/render/cameras_for_config.h"
#include "actor/env/scene_view.h"
#include "actor/env/uav_coverage.h"
#include "actor/eval/perception.h"
#include "common/config/config_cli.h"
#include "common/config/config_loader.h"

using namespace cfsnav;

int main(int argc, char** argv) {
  FlagParser flags("cfsnav-perception", "How many pixels another UAV covers, and whether a policy reacts to it.");
  CommonFlags common;
  AddCommonFlags(&flags, &common);
  std::string checkpoint_path, out_dir;
  std::vector<double> distances = {1, 2, 3, 4, 6, 8, 10, 12};
  int64_t placements = 16;
  flags.AddString("checkpoint", &checkpoint_path, "a run directory or checkpoint: its config and policy");
  flags.AddDoubleList("distances", &distances, {0.01, 1000}, "comma-separated distances to the other UAV, metres");
  flags.AddInt("placements", &placements, {1, 1024}, "heights of the other UAV per distance, across one pixel");
  flags.AddString("out", &out_dir, "with --checkpoint: write approach.png here (created)");
  std::optional<checkpoint::CheckpointPolicy> checkpoint;
  MainSpec spec{
      "perception", &flags, &common, nullptr, [&](const config::Config& cfg) -> Status {
        const auto cameras = actor::env::render::CamerasForConfig(cfg);
        CFSNAV_ASSIGN_OR_RETURN(const auto coverage,
                                actor::env::MeasureUavCoverage(cfg, distances, static_cast<int>(placements), cameras));
        std::printf("camera %dx%d, %.0f deg, %d ray(s) per pixel side; %lld heights across a pixel\n",
                    cfg.camera().width(), cfg.camera().height(), cfg.camera().horizontal_fov_deg(),
                    cfg.camera().samples_per_pixel(), static_cast<long long>(placements));
        std::printf("| distance m | pinhole height px | pinhole span px | covered px (mean, min-max) | seen %% |\n");
        std::printf("|---|---|---|---|---|\n");
        for (const auto& c : coverage) {
          std::printf("| %.1f | %.2f | %.2f | %.1f (%d-%d) | %.0f |\n", c.distance, c.projected_height_px,
                      c.projected_span_px, c.mean_pixels, c.min_pixels, c.max_pixels, 100 * c.seen_fraction);
        }
        if (!checkpoint) return Status::Ok();
        std::vector<float> approach;
        CFSNAV_ASSIGN_OR_RETURN(const auto reactions,
                                actor::eval::MeasureReaction(cfg, *checkpoint, distances, cameras, &approach));
        std::printf("\npolicy %s (%lld updates): UAV 0's mean action with UAV 1 ahead and alone\n",
                    checkpoint->source.c_str(), static_cast<long long>(checkpoint->updates));
        std::printf("| distance m | forward | climb | steer | largest change |\n|---|---|---|---|---|\n");
        for (const auto& r : reactions) {
          std::printf("| %.1f | %+.3f / %+.3f | %+.3f / %+.3f | %+.3f / %+.3f | %.3f |\n", r.distance, r.with[0],
                      r.alone[0], r.with[1], r.alone[1], r.with[2], r.alone[2], r.change());
        }
        if (out_dir.empty()) return Status::Ok();
        std::error_code ec;
        std::filesystem::create_directories(out_dir, ec);
        if (ec) return InvalidArgument("--out = \"" + out_dir + "\": " + ec.message());
        const auto model = obs::CameraModel::FromConfig(cfg.camera());
        std::vector<std::string> labels;
        for (const double d : distances) {
          char label[32];
          std::snprintf(label, sizeof label, "%g m", d);
          labels.push_back(label);
        }
        CFSNAV_RETURN_IF_ERROR(actor::env::WriteDepthGrid(approach, static_cast<int>(distances.size()), model,
                                                          out_dir + "/approach.png", labels));
        std::printf("\nwrote %s/approach.png (each image labelled with its distance)\n", out_dir.c_str());
        return Status::Ok();
      }};
  spec.source = [&]() -> Expected<config::Config> {
    if (checkpoint_path.empty() == common.config_path.empty()) {
      return InvalidArgument("give --config or --checkpoint (a checkpoint brings its config), one of them");
    }
    if (checkpoint_path.empty()) return LoadConfigFile(common.config_path);
    CFSNAV_ASSIGN_OR_RETURN(checkpoint, checkpoint::LoadCheckpointPolicy(checkpoint_path));
    return checkpoint->config;
  };
  return RunMain(spec, argc, argv);
}
