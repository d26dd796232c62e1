// Scenario names: a compact way to say "this scene, these obstacles, this initialisation, this
// many UAVs" on a command line (cfsnav-scene, cfsnav-eval), applied on top of a config's env:
//   forest                         the forest background, the config's obstacles and the rest
//   forest/cylinder:4              ... with 4 cylinders (replacing the config's obstacles)
//   snow_mountain/cube:2/sphere:3/circle/uavs:10
//   forest/cube:4/on_path          4 cubes of 1-2 m, each in some UAV's way (ObstacleSpec.ON_PATH)
//   forest/disc/uavs:8/realism:airsim_ros   the disc reading of the circle, in AirSim's world
// Parts after the scene, in any order: SHAPE:COUNT (cube, sphere, triangle, cylinder, uav; repeat
// to mix), on_path (every obstacle placed on a path; those the scenario names sized 1-2 m),
// random, circle, circle_jitter or disc (env.initialisation), head_on (every pair of UAVs 2k,
// 2k+1 drawn head-on at random, env.head_on_pair_fraction = 1), uavs:N, realism:NAME (the
// realism profile configs/realism/NAME.pbtxt, read relative to the working directory as the
// suite "paper" is, in place of the config's realism) and lockstep (no realism: the config's
// cleared). The config's head-on pair options, a training curriculum, are cleared first.
// Errors name the part. Thread-safe; pure but for realism:NAME's file.
#pragma once

#include <string>

#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

Status ApplyScenario(const std::string& name, config::Config* config);

// The file of the realism profile NAME: configs/realism/NAME.pbtxt. NAME: letters, digits, _ and -.
Expected<std::string> RealismProfilePath(const std::string& name);

}  // namespace cfsnav::actor::env
