// sphere: floating at a random height inside the volume.
#include "actor/env/obstacles/shapes.h"

namespace cfsnav::actor::env {

Primitive SphereObstacle::Make(const config::ObstacleSpec& spec, const Spot& at, const ArenaSize& arena,
                               std::mt19937_64* rng) const {
  const double d = DrawSize(spec, rng);
  return {PrimitiveKind::kSphere,
          PrimitiveRole::kObstacle,
          {at.x, at.y, DrawFloatingCentre(d, at, arena, rng)},
          {d, d, d},
          0};
}

}  // namespace cfsnav::actor::env
