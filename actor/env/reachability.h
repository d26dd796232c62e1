// Whether a UAV can fly from its start to its goal: a grid of the flight volume (cells of
// `cell` metres, stacked in altitude above the local ground, so the grid follows the terrain)
// whose free cells keep the UAV's radius from the walls, the floor and the ceiling, and the
// UAV's radius plus `clearance` from every solid (scenery, obstacles; their conservative
// bounding cylinders). Two points are connected when their cells are free and joined by
// face-adjacent free cells. Solids are rasterised into the cells near them; a world builds its
// scenery's grid once and each episode adds its obstacles to a copy. Immutable after
// construction; thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "actor/env/geometry.h"
#include "actor/env/scenes/scene.h"

namespace cfsnav::actor::env {

class ReachabilityGrid {
 public:
  ReachabilityGrid(const ArenaSize& arena, const Terrain& terrain, const Geometry& solids, double uav_radius,
                   double clearance, double cell = 0.25);
  // `base` with more solids.
  ReachabilityGrid(const ReachabilityGrid& base, const Geometry& more_solids);

  bool Free(const Eigen::Vector3d& p) const;
  bool Connected(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  double FreeFraction() const;

 private:
  // The cell holding p, or -1 outside the grid.
  long CellOf(const Eigen::Vector3d& p) const;
  long Index(int i, int j, int k) const { return (static_cast<long>(k) * ny_ + j) * nx_ + i; }
  Eigen::Vector3d Centre(int i, int j, int k) const;
  void Block(const Primitive& solid);
  // Connected components of the free cells (6-neighbourhood), by flood fill.
  void Label();

  ArenaSize arena_;
  const Terrain* terrain_;
  double cell_, keep_;  // keep_: the UAV's radius plus the clearance
  int nx_, ny_, nz_;
  std::vector<int32_t> label_;  // per cell: -1 blocked, else its connected component
};

}  // namespace cfsnav::actor::env
