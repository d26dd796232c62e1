#include "actor/env/reachability.h"

#include <algorithm>
#include <cmath>

namespace cfsnav::actor::env {

ReachabilityGrid::ReachabilityGrid(const ArenaSize& arena, const Terrain& terrain, const Geometry& solids,
                                   double uav_radius, double clearance, double cell)
    : arena_(arena),
      terrain_(&terrain),
      cell_(cell),
      keep_(uav_radius + clearance),
      nx_(static_cast<int>(std::ceil(arena.x / cell))),
      ny_(static_cast<int>(std::ceil(arena.y / cell))),
      nz_(static_cast<int>(std::ceil(arena.z / cell))) {
  label_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, 0);
  // The volume's own bounds: the UAV's radius from walls, floor and ceiling.
  for (int k = 0; k < nz_; ++k) {
    for (int j = 0; j < ny_; ++j) {
      for (int i = 0; i < nx_; ++i) {
        const Eigen::Vector3d c = Centre(i, j, k);
        const double altitude = (k + 0.5) * cell;
        if (std::abs(c.x()) > 0.5 * arena.x - uav_radius || std::abs(c.y()) > 0.5 * arena.y - uav_radius ||
            altitude < uav_radius || altitude > arena.z - uav_radius) {
          label_[Index(i, j, k)] = -1;
        }
      }
    }
  }
  for (const Primitive& p : solids) Block(p);
  Label();
}

ReachabilityGrid::ReachabilityGrid(const ReachabilityGrid& base, const Geometry& more_solids) : ReachabilityGrid(base) {
  for (int32_t& l : label_) l = l < 0 ? -1 : 0;
  for (const Primitive& p : more_solids) Block(p);
  Label();
}

Eigen::Vector3d ReachabilityGrid::Centre(int i, int j, int k) const {
  const double x = -0.5 * arena_.x + (i + 0.5) * cell_, y = -0.5 * arena_.y + (j + 0.5) * cell_;
  return {x, y, terrain_->HeightAt(x, y) + (k + 0.5) * cell_};
}

void ReachabilityGrid::Block(const Primitive& p) {
  if (p.kind == PrimitiveKind::kTerrain) return;  // the floor, already the grid's base
  // Over the columns its footprint (plus the clearance) can reach.
  const double reach = p.FootprintRadius() + keep_;
  const int i0 = std::max(0, static_cast<int>(std::floor((p.center.x() - reach + 0.5 * arena_.x) / cell_)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((p.center.x() + reach + 0.5 * arena_.x) / cell_)));
  const int j0 = std::max(0, static_cast<int>(std::floor((p.center.y() - reach + 0.5 * arena_.y) / cell_)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((p.center.y() + reach + 0.5 * arena_.y) / cell_)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      for (int k = 0; k < nz_; ++k) {
        if (p.ClearanceTo(Centre(i, j, k)) < keep_) label_[Index(i, j, k)] = -1;
      }
    }
  }
}

void ReachabilityGrid::Label() {
  int32_t next = 1;
  std::vector<long> stack;
  for (long start = 0; start < static_cast<long>(label_.size()); ++start) {
    if (label_[start] != 0) continue;
    label_[start] = next;
    stack.push_back(start);
    while (!stack.empty()) {
      const long c = stack.back();
      stack.pop_back();
      const int i = static_cast<int>(c % nx_), j = static_cast<int>((c / nx_) % ny_),
                k = static_cast<int>(c / (nx_ * static_cast<long>(ny_)));
      const int neighbours[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                                    {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
      for (const auto& n : neighbours) {
        if (n[0] < 0 || n[1] < 0 || n[2] < 0 || n[0] >= nx_ || n[1] >= ny_ || n[2] >= nz_) continue;
        const long m = Index(n[0], n[1], n[2]);
        if (label_[m] != 0) continue;
        label_[m] = next;
        stack.push_back(m);
      }
    }
    ++next;
  }
}

long ReachabilityGrid::CellOf(const Eigen::Vector3d& p) const {
  const int i = static_cast<int>(std::floor((p.x() + 0.5 * arena_.x) / cell_));
  const int j = static_cast<int>(std::floor((p.y() + 0.5 * arena_.y) / cell_));
  const int k = static_cast<int>(std::floor((p.z() - terrain_->HeightAt(p.x(), p.y())) / cell_));
  if (i < 0 || j < 0 || k < 0 || i >= nx_ || j >= ny_ || k >= nz_) return -1;
  return Index(i, j, k);
}

bool ReachabilityGrid::Free(const Eigen::Vector3d& p) const {
  const long c = CellOf(p);
  return c >= 0 && label_[c] > 0;
}

bool ReachabilityGrid::Connected(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const long ca = CellOf(a), cb = CellOf(b);
  return ca >= 0 && cb >= 0 && label_[ca] > 0 && label_[ca] == label_[cb];
}

double ReachabilityGrid::FreeFraction() const {
  const auto free = std::count_if(label_.begin(), label_.end(), [](int32_t l) { return l > 0; });
  return static_cast<double>(free) / static_cast<double>(label_.size());
}

}  // namespace cfsnav::actor::env
