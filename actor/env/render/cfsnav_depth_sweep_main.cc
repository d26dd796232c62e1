// cfsnav-depth-sweep: every depth-camera backend against Bullet's ray cast, pixel by pixel
// (actor/env/depth_sweep.h), in every scene with 2 obstacles of each shape. Prints a line per
// backend and scene (agreement, pixels compared, what the disagreeing pixels saw), the worst
// pixels with their pose and the object the ray met, and a table. Exit 1 when a backend agrees
// on less than --min-agreement of the pixels compared in some scene.
//   build/bin/cfsnav-depth-sweep [--backend egl|embree|all] [--scene all|playground|...]
//       [--poses 1000] [--seed 1] [--size 64] [--uavs 8] [--worst 5] [--min-agreement 0.999]
#include <cctype>
#include <cstdio>
#include <iostream>
#include <vector>

#include "actor/env/depth_sweep.h"
#include "actor/env/render/cameras_for_config.h"
#include "common/util/flags.h"
#include "common/util/memory.h"

namespace {

using namespace cfsnav;

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  KeepFreedMemory();  // Mesa's per-frame buffers (docs/journal/test-worlds.md, "Speed of the new worlds")
  FlagParser flags("cfsnav-depth-sweep", "Depth cameras against Bullet's ray cast over random poses, per scene.");
  std::string backend = "all", scene = "all";
  int64_t poses = 1000, seed = 1, size = 64, uavs = 8, worst = 5;
  double min_agreement = 0.999;
  flags.AddString("backend", &backend, "egl, embree or all (default all)");
  flags.AddString("scene", &scene, "playground, grassland, snow_mountain, forest or all (default all)");
  flags.AddInt("poses", &poses, {1, 10000000}, "camera images per scene (default 1000)");
  flags.AddInt("seed", &seed, {0, 1LL << 62}, "world, obstacle and pose seed (default 1)");
  flags.AddInt("size", &size, {16, 512}, "image width and height, pixels (default 64)");
  flags.AddInt("uavs", &uavs, {1, 64}, "cameras per render, the swarm (default 8)");
  flags.AddInt("worst", &worst, {0, 1000}, "worst pixels printed per backend and scene (default 5)");
  flags.AddDouble("min-agreement", &min_agreement, {0, 1}, "the pass mark (default 0.999)");
  if (Status s = flags.Parse(argc, argv); !s.ok() || flags.help_requested()) {
    std::cerr << (s.ok() ? flags.Usage() : s.message() + "\n");
    return s.ok() ? 0 : 2;
  }
  std::vector<config::CameraConfig::Backend> backends;
  if (backend == "egl" || backend == "all") backends.push_back(config::CameraConfig::EGL);
  if (backend == "embree" || backend == "all") backends.push_back(config::CameraConfig::EMBREE);
  if (backends.empty()) {
    std::cerr << "--backend = \"" << backend << "\": expected egl, embree or all\n";
    return 2;
  }
  std::vector<config::EnvConfig::Scene> scenes;
  for (const auto s : {config::EnvConfig::PLAYGROUND, config::EnvConfig::GRASSLAND, config::EnvConfig::SNOW_MOUNTAIN,
                       config::EnvConfig::FOREST}) {
    if (scene == "all" || scene == Lower(config::EnvConfig::Scene_Name(s))) scenes.push_back(s);
  }
  if (scenes.empty()) {
    std::cerr << "--scene = \"" << scene << "\": expected playground, grassland, snow_mountain, forest or all\n";
    return 2;
  }
  actor::env::SweepOptions options;
  options.poses = static_cast<int>(poses);
  options.seed = static_cast<uint64_t>(seed);
  options.worst = static_cast<int>(worst);

  struct Row {
    std::string backend, scene;
    actor::env::SweepReport report;
  };
  std::vector<Row> rows;
  bool pass = true;
  for (const auto b : backends) {
    for (const auto s : scenes) {
      config::Config cfg = actor::env::SweepConfig(s, static_cast<int>(uavs), static_cast<int>(size));
      cfg.mutable_camera()->set_backend(b);
      const std::string name = Lower(config::CameraConfig::Backend_Name(b)),
                        where = Lower(config::EnvConfig::Scene_Name(s));
      auto report = actor::env::SweepDepthCameras(cfg, actor::env::render::CamerasForConfig(cfg), options);
      if (!report.ok()) {
        std::cerr << "cfsnav-depth-sweep: " << name << " in " << where << ": " << report.status().message() << "\n";
        return 1;
      }
      const actor::env::SweepReport& r = *report;
      pass &= r.agreement() >= min_agreement;
      std::printf(
          "%s, %s: %.4f %% of %ld pixels agree (%ld on geometry; %ld within a pixel of a silhouette, not "
          "compared)%s\n",
          name.c_str(), where.c_str(), 100 * r.agreement(), r.compared, r.on_geometry, r.silhouette,
          r.agreement() >= min_agreement ? "" : "  BELOW THE PASS MARK");
      for (const auto& [object, count] : r.disagreeing_by_object) {
        std::printf("  disagreeing on %s: %ld\n", object.c_str(), count);
      }
      for (const auto& p : r.worst) {
        std::printf(
            "  %.3f m off: camera %.3f m, ray cast %.3f m, image %d (%s pose at (%.2f, %.2f, %.2f), yaw %.3f) "
            "pixel (%d, %d): %s\n",
            p.error, p.camera, p.ray_cast, p.image, p.pose_kind.c_str(), p.position.x(), p.position.y(), p.position.z(),
            p.yaw, p.u, p.v, p.object.c_str());
      }
      std::fflush(stdout);
      rows.push_back({name, where, r});
    }
  }
  std::printf(
      "\n| backend | scene | images | pixels compared | on geometry | agree within 2 cm + 1 %% | worst |\n"
      "|---|---|---|---|---|---|---|\n");
  for (const Row& row : rows) {
    std::printf("| %s | %s | %ld | %ld | %ld | %.3f %% | %.3f m |\n", row.backend.c_str(), row.scene.c_str(), poses,
                row.report.compared, row.report.on_geometry, 100 * row.report.agreement(),
                row.report.worst.empty() ? 0.0 : row.report.worst.front().error);
  }
  return pass ? 0 : 1;
}
