// playground (training): open flat ground, nothing else in view.
#include "actor/sim/scenes/scenes.h"

namespace cfsnav::sim {

const char* PlaygroundScene::name() const { return "playground"; }

Geometry PlaygroundScene::Background(const ArenaSize& arena, uint64_t) const { return {Ground(arena)}; }

}  // namespace cfsnav::sim
