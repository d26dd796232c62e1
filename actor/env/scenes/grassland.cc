// grassland: rolling ground (+-relief_m inside the volume) rising to low hills beyond the
// walls (0.2-0.5 slope_height_m, 6 m beyond edge_near_m), with bushes and hay bales (round, standing; square
// ones stacked two high) along the walls, and more bushes behind.
#include <algorithm>
#include <cmath>

#include "actor/env/scenes/scenes.h"

namespace cfsnav::actor::env {

const char* GrasslandScene::name() const { return "grassland"; }

Geometry GrasslandScene::Background(const ArenaSize& arena, const config::SceneryConfig& sc, uint64_t seed) const {
  std::mt19937_64 rng(seed);
  const auto relief = RandomRelief(5, 6.0, 16.0, &rng);
  const auto hills = RandomRelief(3, 10.0, 25.0, &rng);
  const auto terrain = SampleTerrain(arena, [&](double x, double y) {
    const double rise =
        Slope(OutsideWalls(arena, x, y), sc.edge_near_m(), 6.0, 0.5 * sc.slope_height_m() * (0.7 + 0.3 * hills(x, y)));
    return sc.relief_m() * relief(x, y) + rise;
  });
  Geometry g{Ground(arena, terrain->MinHeight()), TerrainPrimitive(terrain)};
  std::uniform_real_distribution<double> bush(0.8, 2.2), unit(0, 1), yaw(-3.14159, 3.14159);
  const auto bush_at = [&](double x, double y) {
    const double d = bush(rng);
    g.push_back(Standing(*terrain, PrimitiveKind::kSphere, x, y, {d, d, d}, 0, 0.25 * d));
  };
  ScatterAlongEdges(arena, sc.edge_near_m(), sc.edge_far_m(), EdgeCount(arena, sc, sc.edge_spacing_m()), &rng,
                    [&](double x, double y) {
                      const double kind = unit(rng);
                      if (kind < 0.5) return bush_at(x, y);
                      if (kind < 0.8) {  // a round bale, standing
                        const double d = 1.2 + 0.4 * unit(rng), h = 1.0 + 0.4 * unit(rng);
                        return g.push_back(Standing(*terrain, PrimitiveKind::kCylinder, x, y, {d, d, h}));
                      }
                      // A stack of square bales: 1.2 x 0.9 x 0.8 m each, two or three high.
                      const int high = 2 + (unit(rng) < 0.4);
                      g.push_back(Standing(*terrain, PrimitiveKind::kBox, x, y, {1.2, 0.9, 0.8 * high}, yaw(rng)));
                    });
  ScatterAlongEdges(arena, sc.edge_far_m() + 1.0, sc.edge_far_m() + 12.0, 30, &rng, bush_at);
  return g;
}

}  // namespace cfsnav::actor::env
