// sphere: floating at a random height inside the volume.
#include "actor/env/obstacles/shapes.h"

namespace cfsnav::actor::env {

Primitive SphereObstacle::Make(const config::ObstacleSpec& spec, double x, double y, const ArenaSize& arena,
                               std::mt19937_64* rng) const {
  const double d = DrawSize(spec, rng);
  return {PrimitiveKind::kSphere, PrimitiveRole::kSolid, {x, y, DrawFloatingCentre(d, arena, rng)}, {d, d, d}, 0};
}

}  // namespace cfsnav::actor::env
