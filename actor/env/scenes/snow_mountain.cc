// snow_mountain: uneven ground inside the volume (+-0.4 relief_m) and steep slopes rising from
// edge_near_m beyond the walls (to 0.6-1.0 slope_height_m 6 m further out, varying with
// bearing), rocks and boulders along the walls and a few in the volume's outer band.
#include <algorithm>
#include <cmath>

#include "actor/env/scenes/scenes.h"

namespace cfsnav::actor::env {

const char* SnowMountainScene::name() const { return "snow_mountain"; }

Geometry SnowMountainScene::Background(const ArenaSize& arena, const config::SceneryConfig& sc, uint64_t seed) const {
  std::mt19937_64 rng(seed);
  const auto bumps = RandomRelief(6, 3.0, 9.0, &rng);
  const auto ridges = RandomRelief(4, 12.0, 30.0, &rng);
  const double near = sc.edge_near_m();
  const auto terrain = SampleTerrain(arena, [&](double x, double y) {
    const double slope = Slope(OutsideWalls(arena, x, y), near, 6.0, sc.slope_height_m() * (0.8 + 0.2 * ridges(x, y)));
    return 0.4 * sc.relief_m() * bumps(x, y) + slope;
  });
  Geometry g{Ground(arena, terrain->MinHeight()), TerrainPrimitive(terrain)};
  std::uniform_real_distribution<double> rock(0.8, 2.5), boulder(0.8, 1.6), squash(0.6, 1.0), yaw(-3.14159, 3.14159),
      unit(0, 1);
  const auto rock_at = [&](double x, double y, double d) {
    if (unit(rng) < 0.5) {
      g.push_back(Standing(*terrain, PrimitiveKind::kSphere, x, y, {d, d, d}, 0, squash(rng) * 0.4 * d));
    } else {
      // Drawn in a fixed order (arguments of one call are evaluated in an unspecified order).
      const double turn = yaw(rng), wide = squash(rng) * d, high = squash(rng) * d;
      g.push_back(Standing(*terrain, PrimitiveKind::kBox, x, y, {d, wide, high}, turn, 0.1 * d));
    }
  };
  ScatterAlongEdges(arena, near, sc.edge_far_m(), EdgeCount(arena, sc, sc.edge_spacing_m()), &rng,
                    [&](double x, double y) { rock_at(x, y, rock(rng)); });
  ScatterInBand(arena, sc.band_width_m(), 0.2 * sc.band_density(), 0.5, &rng,
                [&](double x, double y) { rock_at(x, y, boulder(rng)); });
  return g;
}

}  // namespace cfsnav::actor::env
