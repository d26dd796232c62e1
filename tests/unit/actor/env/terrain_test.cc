#include "actor/env/terrain.h"

#include <random>

#include <gtest/gtest.h>

namespace cfsnav::actor::env {
namespace {

Terrain Bumpy() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> h(-1.0f, 2.0f);
  std::vector<float> heights(6 * 5);
  for (float& v : heights) v = h(rng);
  return Terrain(-2.5, -1.0, 1.0, 5, 4, heights);
}

// HeightAt is the surface of the very triangles Bullet and the renderer get: at random points,
// the triangle of Tiles() whose footprint holds the point, interpolated barycentrically.
TEST(TerrainTest, HeightAtIsTheSurfaceOfItsTriangles) {
  const Terrain t = Bumpy();
  const auto tiles = t.Tiles(2);
  std::size_t triangles = 0;
  for (const auto& tile : tiles) triangles += tile.triangles.size() / 9;
  EXPECT_EQ(triangles, 2u * 5 * 4);  // every cell, two triangles
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ux(-2.5, 2.5), uy(-1.0, 3.0);
  for (int k = 0; k < 500; ++k) {
    const double x = ux(rng), y = uy(rng);
    bool found = false;
    for (const auto& tile : tiles) {
      const std::vector<float>& v = tile.triangles;
      for (std::size_t i = 0; i + 8 < v.size() && !found; i += 9) {
        const double x0 = v[i], y0 = v[i + 1], x1 = v[i + 3], y1 = v[i + 4], x2 = v[i + 6], y2 = v[i + 7];
        const double det = (y1 - y2) * (x0 - x2) + (x2 - x1) * (y0 - y2);
        const double a = ((y1 - y2) * (x - x2) + (x2 - x1) * (y - y2)) / det;
        const double b = ((y2 - y0) * (x - x2) + (x0 - x2) * (y - y2)) / det;
        if (a < -1e-9 || b < -1e-9 || a + b > 1 + 1e-9) continue;
        found = true;
        EXPECT_NEAR(t.HeightAt(x, y), a * v[i + 2] + b * v[i + 5] + (1 - a - b) * v[i + 8], 1e-5) << x << ", " << y;
      }
      // Every vertex of a tile lies inside its bounding sphere.
      for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
        EXPECT_LE((Eigen::Vector3d(v[i], v[i + 1], v[i + 2]) - tile.centre).norm(), tile.radius + 1e-5);
      }
    }
    EXPECT_TRUE(found) << x << ", " << y;
  }
}

TEST(TerrainTest, FlatOutsideItsGridAndWhenEmpty) {
  const Terrain t = Bumpy();
  EXPECT_EQ(t.HeightAt(-2.6, 0.0), 0.0);
  EXPECT_EQ(t.HeightAt(0.0, 3.01), 0.0);
  const Terrain flat;
  EXPECT_TRUE(flat.flat());
  EXPECT_EQ(flat.HeightAt(3, 4), 0.0);
  EXPECT_TRUE(flat.Tiles().empty());
  EXPECT_LE(t.LowestUnder(0.0, 1.0, 0.7), t.HeightAt(0.0, 1.0));
}

}  // namespace
}  // namespace cfsnav::actor::env
