// snow_mountain: mountains (tall cones of varied size) in a ring around the arena, filling the
// horizon the camera sees.
#include "actor/sim/scenes/scenes.h"

namespace cfsnav::sim {

const char* SnowMountainScene::name() const { return "snow_mountain"; }

Geometry SnowMountainScene::Background(const ArenaSize& arena, uint64_t seed) const {
  Geometry g{Ground(arena)};
  std::mt19937_64 rng(seed);
  const double edge = 0.5 * std::hypot(arena.x, arena.y) + 4.0;
  std::uniform_real_distribution<double> base(8.0, 18.0), height(5.0, 14.0), yaw(0.0, 6.283);
  // Base radii reach 9 m: start the ring that far out so that no slope enters the arena.
  Scatter(28, edge + 9.0, edge + 22.0, &rng, [&](double x, double y, std::mt19937_64* r) {
    const double d = base(*r), h = height(*r);
    g.push_back({PrimitiveKind::kCone, PrimitiveRole::kSolid, {x, y, 0.5 * h}, {d, d, h}, yaw(*r)});
  });
  return g;
}

}  // namespace cfsnav::sim
