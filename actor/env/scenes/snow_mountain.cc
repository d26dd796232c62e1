// snow_mountain: mountains (tall cones of varied size) in a ring just outside the arena,
// filling the horizon the camera sees within its range.
#include "actor/env/scenes/scenes.h"

namespace cfsnav::actor::env {

const char* SnowMountainScene::name() const { return "snow_mountain"; }

Geometry SnowMountainScene::Background(const ArenaSize& arena, uint64_t seed) const {
  Geometry g{Ground(arena)};
  std::mt19937_64 rng(seed);
  const double half_diagonal = 0.5 * std::hypot(arena.x, arena.y);
  std::uniform_real_distribution<double> base(8.0, 18.0), height(5.0, 14.0), yaw(0.0, 6.283), angle(0.0, 6.283),
      gap(1.0, 6.0);
  // Each foot just outside the arena (so the slopes fill the 20 m view) and never inside it.
  for (int i = 0; i < 28; ++i) {
    const double d = base(rng), h = height(rng), a = angle(rng);
    const double r = half_diagonal + 0.5 * d + gap(rng);
    g.push_back({PrimitiveKind::kCone,
                 PrimitiveRole::kSolid,
                 {r * std::cos(a), r * std::sin(a), 0.5 * h},
                 {d, d, h},
                 yaw(rng)});
  }
  return g;
}

}  // namespace cfsnav::actor::env
