// cylinder: a vertical pillar standing on the ground.
#include "actor/env/obstacles/shapes.h"

namespace cfsnav::actor::env {

Primitive CylinderObstacle::Make(const config::ObstacleSpec& spec, double x, double y, const ArenaSize& arena,
                                 std::mt19937_64* rng) const {
  const double d = DrawSize(spec, rng), h = DrawHeight(spec, arena, rng);
  return {PrimitiveKind::kCylinder, PrimitiveRole::kSolid, {x, y, 0.5 * h}, {d, d, h}, 0};
}

}  // namespace cfsnav::actor::env
