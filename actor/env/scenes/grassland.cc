// grassland: gently rolling ground (low wide mounds) with bushes around the arena.
#include "actor/env/scenes/scenes.h"

namespace cfsnav::actor::env {

const char* GrasslandScene::name() const { return "grassland"; }

Geometry GrasslandScene::Background(const ArenaSize& arena, uint64_t seed) const {
  Geometry g{Ground(arena)};
  std::mt19937_64 rng(seed);
  const double edge = 0.5 * std::hypot(arena.x, arena.y) + 5.0;  // a mound's foot stays outside
  std::uniform_real_distribution<double> bush(0.8, 2.2), mound(4.0, 9.0);
  // Within the camera's 20 m: sparse bushes near the arena, low mounds a little further.
  Scatter(150, edge - 3.0, edge + 10.0, &rng, [&](double x, double y, std::mt19937_64* r) {
    const double d = bush(*r);
    g.push_back({PrimitiveKind::kSphere, PrimitiveRole::kSolid, {x, y, 0.35 * d}, {d, d, d}, 0});
  });
  Scatter(16, edge + 5.0, edge + 16.0, &rng, [&](double x, double y, std::mt19937_64* r) {
    const double d = mound(*r);
    g.push_back({PrimitiveKind::kCone, PrimitiveRole::kSolid, {x, y, 0.75}, {d, d, 1.5}, 0});
  });
  return g;
}

}  // namespace cfsnav::actor::env
