// Scenes: what lies around the flight volume, the backgrounds the paper trains and tests in.
// Each is one implementation of Scene (one file each); they differ in what the depth camera
// sees beyond the arena. MakeScene() picks by config. Immutable after construction.
#pragma once

#include <cstdint>
#include <memory>

#include "actor/env/geometry.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

struct ArenaSize {
  double x = 16, y = 16, z = 4;  // metres; x, y centred on 0, z from the ground up
};

class Scene {
 public:
  virtual ~Scene() = default;
  virtual const char* name() const = 0;
  // Ground and scenery (solid), built once per world from the scene's seed; never inside the
  // arena's flight volume.
  virtual Geometry Background(const ArenaSize& arena, uint64_t seed) const = 0;
};

std::unique_ptr<Scene> MakeScene(config::EnvConfig::Scene scene);

// The flight volume's invisible walls and ceiling (boundary role), common to every scene.
Geometry ArenaBoundary(const ArenaSize& arena);
// A flat ground slab under everything (solid), common to every scene.
Primitive Ground(const ArenaSize& arena);

}  // namespace cfsnav::actor::env
