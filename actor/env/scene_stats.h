// What a scene puts in front of a UAV, measured over seeded poses (the starts of a
// one-UAV swarm, so no other UAV is in view; the config's obstacles left out): the share of
// pixels above the horizon nearer than 8 m, the distribution of the safety term's d_min
// (hazard_depth.h, and the whole image's minimum for comparison), and the share of start-goal
// lines passing within 2 m of scenery. cfsnav-scene --stats prints it. Pure function of its
// inputs; call from one thread (it renders).
#pragma once

#include <string>
#include <vector>

#include "actor/env/swarm_env.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

struct SceneStats {
  int poses = 0;
  double near_above_horizon = 0;                        // fraction of above-horizon pixels nearer than kNearDepth
  double lines_near_scenery = 0;                        // fraction of start-goal lines within kLineReach of scenery
  std::vector<double> hazard_depth, whole_image_depth;  // d_min per pose, sorted
  double safe_distance = 0;                             // the config's d_safe

  static constexpr double kNearDepth = 8.0, kLineReach = 2.0;  // metres
  // The q-quantile (0..1) of a sorted sample.
  static double Quantile(const std::vector<double>& sorted, double q);
  // "forest  0.213  ..." : one row of the table Header() heads.
  static std::string Header();
  std::string Row(const std::string& scene) const;
};

// `poses` resets of a one-UAV copy of `config` (episode seeds config.seed() + k).
Expected<SceneStats> MeasureScene(const config::Config& config, int poses, const CameraFactory& cameras);

}  // namespace cfsnav::actor::env
