// grassland: gently rolling ground (low wide mounds) with sparse bushes beyond the arena.
#include "actor/sim/scenes/scenes.h"

namespace cfsnav::sim {

const char* GrasslandScene::name() const { return "grassland"; }

Geometry GrasslandScene::Background(const ArenaSize& arena, uint64_t seed) const {
  Geometry g{Ground(arena)};
  std::mt19937_64 rng(seed);
  const double edge = 0.5 * std::hypot(arena.x, arena.y) + 2.0;
  std::uniform_real_distribution<double> bush(0.6, 1.6), mound(4.0, 9.0);
  Scatter(40, edge, edge + 25.0, &rng, [&](double x, double y, std::mt19937_64* r) {
    const double d = bush(*r);
    g.push_back({PrimitiveKind::kSphere, PrimitiveRole::kSolid, {x, y, 0.35 * d}, {d, d, d}, 0});
  });
  Scatter(12, edge + 6.0, edge + 40.0, &rng, [&](double x, double y, std::mt19937_64* r) {
    const double d = mound(*r);
    g.push_back({PrimitiveKind::kCone, PrimitiveRole::kSolid, {x, y, 0.6}, {d, d, 1.2}, 0});
  });
  return g;
}

}  // namespace cfsnav::sim
