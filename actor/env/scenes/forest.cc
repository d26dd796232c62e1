// forest: flat ground; trees (a trunk cylinder reaching above the ceiling and a conical crown)
// and undergrowth (low bushes) bordering the walls, their crowns a canopy over the volume's
// edges; a sparse band of trunks inside the outer band_width_m of the volume; more trees
// behind, filling the far view.
#include <cmath>

#include "actor/env/scenes/scenes.h"

namespace cfsnav::actor::env {

const char* ForestScene::name() const { return "forest"; }

Geometry ForestScene::Background(const ArenaSize& arena, const config::SceneryConfig& sc, uint64_t seed) const {
  Geometry g{Ground(arena)};
  const Terrain flat;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> trunk_d(0.25, 0.5), above_ceiling(0.5, 2.5), crown_d(2.0, 3.0),
      crown_h(2.5, 4.5), bush_d(0.4, 1.0);
  const auto tree = [&](double x, double y) {
    const double td = trunk_d(rng), th = arena.z + above_ceiling(rng), cd = crown_d(rng), ch = crown_h(rng);
    g.push_back(Standing(flat, PrimitiveKind::kCylinder, x, y, {td, td, th}));
    g.push_back({PrimitiveKind::kCone, PrimitiveRole::kScenery, {x, y, th + 0.5 * ch}, {cd, cd, ch}, 0});
  };
  ScatterAlongEdges(arena, sc.edge_near_m(), sc.edge_far_m(), EdgeCount(arena, sc, sc.edge_spacing_m()), &rng, tree);
  ScatterAlongEdges(arena, sc.edge_near_m(), sc.edge_far_m(), EdgeCount(arena, sc, 2 * sc.edge_spacing_m()), &rng,
                    [&](double x, double y) {
                      const double d = bush_d(rng);
                      g.push_back(Standing(flat, PrimitiveKind::kSphere, x, y, {d, d, d}, 0, 0.3 * d));
                    });
  // Inside the volume: the trunks (their crowns are above the ceiling), clear of the walls.
  ScatterInBand(arena, sc.band_width_m(), sc.band_density(), 0.3, &rng, tree);
  ScatterAlongEdges(arena, sc.edge_far_m() + 1.0, sc.edge_far_m() + 12.0, 40, &rng, tree);
  return g;
}

}  // namespace cfsnav::actor::env
