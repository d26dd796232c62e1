// How much of a depth image another UAV covers (issue 31: can UAVs see each other?). UAV 0's
// camera looks level along +x; UAV 1 hovers straight ahead at a distance, at heights spread
// evenly over one pixel's height (the flicker a head-on approach sees: a body under a pixel
// tall is in the image at some heights and gone at others), turned at a seeded yaw. Each
// placement is rendered with and without UAV 1 by the config's cameras (camera.samples_per_pixel
// included); a pixel is covered where UAV 1 brings its depth nearer. Pure; thread-safe with
// a thread-safe camera factory.
#pragma once

#include <span>
#include <vector>

#include "actor/env/swarm_env.h"
#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

struct UavCoverage {
  double distance = 0;     // metres, camera to UAV 1's centre
  double mean_pixels = 0;  // covered pixels, mean over the placements
  int min_pixels = 0, max_pixels = 0;
  double seen_fraction = 0;        // placements with at least one covered pixel
  double projected_height_px = 0;  // the body's height in pixels (pinhole), for comparison
  double projected_span_px = 0;    // its span
};

// `placements` heights per distance (>= 1).
Expected<std::vector<UavCoverage>> MeasureUavCoverage(const config::Config& config, std::span<const double> distances,
                                                      int placements, const CameraFactory& cameras);

}  // namespace cfsnav::actor::env
