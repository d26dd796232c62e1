// Terrain: a height field on a regular grid, the ground of the scenes that are not flat. It is
// the one description of that surface: Bullet collides with its triangles, the renderer draws
// the same triangles (in tiles, so that a camera culls what it cannot see), the flight volume
// follows HeightAt() and placement, the safety term and the reachability check read it.
//
// Grid: (nx + 1) x (ny + 1) vertex heights, vertex (i, j) at (x0 + i * cell, y0 + j * cell);
// each cell is split into two triangles along its (i, j)-(i+1, j+1) diagonal, and HeightAt()
// interpolates on those triangles, so it is exactly the rendered and collided surface. Outside
// the grid the height is 0 (the flat ground slab). A default Terrain is flat everywhere.
// Immutable after construction; thread-safe.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace cfsnav::actor::env {

class Terrain {
 public:
  Terrain() = default;
  Terrain(double x0, double y0, double cell, int nx, int ny, std::vector<float> heights);

  bool flat() const { return heights_.empty(); }
  double HeightAt(double x, double y) const;
  // The lowest height under a disc of radius r at (x, y) (its centre and 8 points of its rim):
  // where a body standing there has its base.
  double LowestUnder(double x, double y, double r) const;
  // Extremes over the grid (0 for a flat terrain).
  double MinHeight() const { return min_; }
  double MaxHeight() const { return max_; }
  // The grid's extent.
  double XMin() const { return x0_; }
  double XMax() const { return x0_ + nx_ * cell_; }
  double YMin() const { return y0_; }
  double YMax() const { return y0_ + ny_ * cell_; }

  // Triangles (x, y, z per vertex, three vertices per triangle) of square tiles of
  // `cells_per_tile` cells, with the centre and radius of each tile's bounding sphere. Bullet
  // and every camera take the same tiles, of kTileCells.
  struct Tile {
    std::vector<float> triangles;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0;
  };
  static constexpr int kTileCells = 8;
  std::vector<Tile> Tiles(int cells_per_tile = kTileCells) const;
  // A tile's side (kTileCells cells), metres: its edges lie on XMin() + k x TileSide() (and Y).
  double TileSide() const { return kTileCells * cell_; }

 private:
  double Vertex(int i, int j) const { return heights_[static_cast<std::size_t>(j) * (nx_ + 1) + i]; }

  double x0_ = 0, y0_ = 0, cell_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<float> heights_;
  double min_ = 0, max_ = 0;
};

}  // namespace cfsnav::actor::env
