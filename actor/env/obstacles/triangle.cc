// triangle: a vertical prism with an equilateral cross-section standing on the ground.
#include "actor/env/obstacles/shapes.h"

namespace cfsnav::actor::env {

Primitive TriangleObstacle::Make(const config::ObstacleSpec& spec, const Spot& at, const ArenaSize& arena,
                                 std::mt19937_64* rng) const {
  const double side = DrawSize(spec, rng), h = DrawHeight(spec, arena, rng);
  return {
      PrimitiveKind::kTriangularPrism, PrimitiveRole::kObstacle, {at.x, at.y, 0.5 * h}, {side, side, h}, DrawYaw(rng)};
}

}  // namespace cfsnav::actor::env
