// playground (training): open flat ground, nothing else in view.
#include "actor/env/scenes/scenes.h"

namespace cfsnav::actor::env {

const char* PlaygroundScene::name() const { return "playground"; }

Geometry PlaygroundScene::Background(const ArenaSize& arena, const config::SceneryConfig&, uint64_t) const {
  return {Ground(arena)};
}

}  // namespace cfsnav::actor::env
