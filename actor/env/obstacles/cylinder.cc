// cylinder: a vertical pillar standing on the ground.
#include "actor/env/obstacles/shapes.h"

namespace cfsnav::actor::env {

Primitive CylinderObstacle::Make(const config::ObstacleSpec& spec, const Spot& at, const ArenaSize& arena,
                                 std::mt19937_64* rng) const {
  const double d = DrawSize(spec, rng), h = DrawHeight(spec, arena, rng);
  return {PrimitiveKind::kCylinder, PrimitiveRole::kObstacle, {at.x, at.y, 0.5 * h}, {d, d, h}, 0};
}

}  // namespace cfsnav::actor::env
