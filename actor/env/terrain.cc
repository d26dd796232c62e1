#include "actor/env/terrain.h"

#include <algorithm>
#include <cmath>

namespace cfsnav::actor::env {

Terrain::Terrain(double x0, double y0, double cell, int nx, int ny, std::vector<float> heights)
    : x0_(x0), y0_(y0), cell_(cell), nx_(nx), ny_(ny), heights_(std::move(heights)) {
  if (heights_.empty()) return;
  const auto [lo, hi] = std::minmax_element(heights_.begin(), heights_.end());
  min_ = *lo;
  max_ = *hi;
}

double Terrain::HeightAt(double x, double y) const {
  if (flat()) return 0.0;
  const double gx = (x - x0_) / cell_, gy = (y - y0_) / cell_;
  if (!(gx >= 0 && gy >= 0 && gx <= nx_ && gy <= ny_)) return 0.0;
  const int i = std::min(static_cast<int>(gx), nx_ - 1), j = std::min(static_cast<int>(gy), ny_ - 1);
  const double fx = gx - i, fy = gy - j;
  const double h00 = Vertex(i, j), h10 = Vertex(i + 1, j), h01 = Vertex(i, j + 1), h11 = Vertex(i + 1, j + 1);
  // The two triangles of Tiles(): (00, 10, 11) below the diagonal, (00, 11, 01) above it.
  if (fx >= fy) return h00 + fx * (h10 - h00) + fy * (h11 - h10);
  return h00 + fy * (h01 - h00) + fx * (h11 - h01);
}

double Terrain::LowestUnder(double x, double y, double r) const {
  double lowest = HeightAt(x, y);
  for (int k = 0; k < 8; ++k) {
    const double a = k * 0.25 * 3.14159265358979323846;
    lowest = std::min(lowest, HeightAt(x + r * std::cos(a), y + r * std::sin(a)));
  }
  return lowest;
}

std::vector<Terrain::Tile> Terrain::Tiles(int cells_per_tile) const {
  std::vector<Tile> tiles;
  if (flat()) return tiles;
  const auto push = [&](Tile* t, int i, int j) {
    t->triangles.push_back(static_cast<float>(x0_ + i * cell_));
    t->triangles.push_back(static_cast<float>(y0_ + j * cell_));
    t->triangles.push_back(static_cast<float>(Vertex(i, j)));
  };
  for (int tj = 0; tj < ny_; tj += cells_per_tile) {
    for (int ti = 0; ti < nx_; ti += cells_per_tile) {
      Tile t;
      const int i1 = std::min(ti + cells_per_tile, nx_), j1 = std::min(tj + cells_per_tile, ny_);
      double lo = Vertex(ti, tj), hi = lo;
      for (int j = tj; j < j1; ++j) {
        for (int i = ti; i < i1; ++i) {
          push(&t, i, j), push(&t, i + 1, j), push(&t, i + 1, j + 1);
          push(&t, i, j), push(&t, i + 1, j + 1), push(&t, i, j + 1);
        }
      }
      for (int j = tj; j <= j1; ++j) {
        for (int i = ti; i <= i1; ++i) lo = std::min(lo, Vertex(i, j)), hi = std::max(hi, Vertex(i, j));
      }
      const double half_x = 0.5 * (i1 - ti) * cell_, half_y = 0.5 * (j1 - tj) * cell_;
      t.centre = {x0_ + ti * cell_ + half_x, y0_ + tj * cell_ + half_y, 0.5 * (lo + hi)};
      t.radius = std::sqrt(half_x * half_x + half_y * half_y + 0.25 * (hi - lo) * (hi - lo));
      tiles.push_back(std::move(t));
    }
  }
  return tiles;
}

}  // namespace cfsnav::actor::env
