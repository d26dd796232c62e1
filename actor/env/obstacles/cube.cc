// cube: equal edges, floating at a random height inside the volume, yawed at random.
#include "actor/env/obstacles/shapes.h"

namespace cfsnav::actor::env {

Primitive CubeObstacle::Make(const config::ObstacleSpec& spec, const Spot& at, const ArenaSize& arena,
                             std::mt19937_64* rng) const {
  const double e = DrawSize(spec, rng);
  return {PrimitiveKind::kBox,
          PrimitiveRole::kObstacle,
          {at.x, at.y, DrawFloatingCentre(e, at, arena, rng)},
          {e, e, e},
          DrawYaw(rng)};
}

}  // namespace cfsnav::actor::env
