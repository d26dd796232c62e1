// The four scene implementations (one .cc each). See scene.h.
#pragma once

#include "actor/env/scenes/scene.h"

namespace cfsnav::actor::env {

class PlaygroundScene : public Scene {
 public:
  const char* name() const override;
  Geometry Background(const ArenaSize& arena, const config::SceneryConfig& scenery, uint64_t seed) const override;
};

class GrasslandScene : public Scene {
 public:
  const char* name() const override;
  Geometry Background(const ArenaSize& arena, const config::SceneryConfig& scenery, uint64_t seed) const override;
};

class SnowMountainScene : public Scene {
 public:
  const char* name() const override;
  Geometry Background(const ArenaSize& arena, const config::SceneryConfig& scenery, uint64_t seed) const override;
};

class ForestScene : public Scene {
 public:
  const char* name() const override;
  Geometry Background(const ArenaSize& arena, const config::SceneryConfig& scenery, uint64_t seed) const override;
};

}  // namespace cfsnav::actor::env
