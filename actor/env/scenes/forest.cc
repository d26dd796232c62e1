// forest: trees (trunk cylinder + conical crown) around and behind the arena, dense enough that
// the camera sees trunks at every bearing.
#include "actor/env/scenes/scenes.h"

namespace cfsnav::actor::env {

const char* ForestScene::name() const { return "forest"; }

Geometry ForestScene::Background(const ArenaSize& arena, uint64_t seed) const {
  Geometry g{Ground(arena)};
  std::mt19937_64 rng(seed);
  const double edge = 0.5 * std::hypot(arena.x, arena.y) + 1.5;
  std::uniform_real_distribution<double> trunk_d(0.25, 0.5), trunk_h(2.0, 4.0), crown_d(1.5, 3.0), crown_h(3.0, 6.0);
  Scatter(90, edge, edge + 14.0, &rng, [&](double x, double y, std::mt19937_64* r) {
    const double td = trunk_d(*r), th = trunk_h(*r), cd = crown_d(*r), ch = crown_h(*r);
    g.push_back({PrimitiveKind::kCylinder, PrimitiveRole::kSolid, {x, y, 0.5 * th}, {td, td, th}, 0});
    g.push_back({PrimitiveKind::kCone, PrimitiveRole::kSolid, {x, y, th + 0.5 * ch}, {cd, cd, ch}, 0});
  });
  return g;
}

}  // namespace cfsnav::actor::env
