// Scenario names: a compact way to say "this scene, these obstacles, this initialisation, this
// many UAVs" on a command line (cfsnav-scene, cfsnav-eval), applied on top of a config's env:
//   forest                         the forest background, the config's obstacles and the rest
//   forest/cylinder:4              ... with 4 cylinders (replacing the config's obstacles)
//   snow_mountain/cube:2/sphere:3/circle/uavs:10
//   forest/cube:4/on_path          4 cubes of 1-2 m, each in some UAV's way (ObstacleSpec.ON_PATH)
// Parts after the scene, in any order: SHAPE:COUNT (cube, sphere, triangle, cylinder, uav; repeat
// to mix), on_path (every obstacle placed on a path; those the scenario names sized 1-2 m),
// random or circle, head_on (every pair of UAVs 2k, 2k+1 drawn head-on at random,
// env.head_on_pair_fraction = 1), uavs:N. The config's head-on pair options, a training
// curriculum, are cleared first. Errors name the part. Pure; thread-safe.
#pragma once

#include <string>

#include "common/util/status.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

Status ApplyScenario(const std::string& name, config::EnvConfig* env);

}  // namespace cfsnav::actor::env
