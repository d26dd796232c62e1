#include "actor/env/scenes/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "actor/env/scenes/scenes.h"

namespace cfsnav::actor::env {

std::unique_ptr<Scene> MakeScene(config::EnvConfig::Scene scene) {
  switch (scene) {
    case config::EnvConfig::PLAYGROUND:
      return std::make_unique<PlaygroundScene>();
    case config::EnvConfig::GRASSLAND:
      return std::make_unique<GrasslandScene>();
    case config::EnvConfig::SNOW_MOUNTAIN:
      return std::make_unique<SnowMountainScene>();
    case config::EnvConfig::FOREST:
      return std::make_unique<ForestScene>();
  }
  return std::make_unique<PlaygroundScene>();
}

Primitive Ground(const ArenaSize& arena, double top) {
  const double span = 4.0 * std::max(arena.x, arena.y) + 200.0;
  return {PrimitiveKind::kBox, PrimitiveRole::kGround, {0, 0, top - 0.5}, {span, span, 1.0}, 0};
}

Primitive TerrainPrimitive(std::shared_ptr<const Terrain> terrain) {
  Primitive p{PrimitiveKind::kTerrain, PrimitiveRole::kGround, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0};
  const double lo = terrain->MinHeight(), hi = terrain->MaxHeight();
  p.center = {0.5 * (terrain->XMin() + terrain->XMax()), 0.5 * (terrain->YMin() + terrain->YMax()), 0.5 * (lo + hi)};
  p.size = {terrain->XMax() - terrain->XMin(), terrain->YMax() - terrain->YMin(), hi - lo};
  p.terrain = std::move(terrain);
  return p;
}

std::shared_ptr<const Terrain> TerrainOf(const Geometry& background) {
  for (const Primitive& p : background) {
    if (p.kind == PrimitiveKind::kTerrain) return p.terrain;
  }
  return std::make_shared<const Terrain>();
}

double Slope(double beyond_wall, double start, double reach, double height) {
  const double t = std::clamp((beyond_wall - start) / reach, 0.0, 1.0);
  return height * (1.0 - (1.0 - t) * (1.0 - t));
}

double OutsideWalls(const ArenaSize& arena, double x, double y) {
  return std::max(std::abs(x) - 0.5 * arena.x, std::abs(y) - 0.5 * arena.y);
}

std::shared_ptr<const Terrain> SampleTerrain(const ArenaSize& arena,
                                             const std::function<double(double, double)>& height) {
  // Beyond the walls by the camera's range (20 m) and the blend; cells of kCell metres (the
  // renderer is triangle-bound: 2 m cells draw a quarter of what 1 m cells do, and the scenes'
  // relief varies over 6 m and more).
  constexpr double kMargin = 24.0, kBlend = 3.0, kCell = 2.0;
  const int nx = static_cast<int>(std::ceil((arena.x + 2 * kMargin) / kCell)),
            ny = static_cast<int>(std::ceil((arena.y + 2 * kMargin) / kCell));
  const double x0 = -0.5 * nx * kCell, y0 = -0.5 * ny * kCell;
  std::vector<float> h(static_cast<std::size_t>(nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double x = x0 + i * kCell, y = y0 + j * kCell;
      const double to_border = std::min({x - x0, -x0 - x, y - y0, -y0 - y});
      const double blend = std::clamp(to_border / kBlend, 0.0, 1.0);
      h[static_cast<std::size_t>(j) * (nx + 1) + i] = static_cast<float>(blend * height(x, y));
    }
  }
  return std::make_shared<const Terrain>(x0, y0, kCell, nx, ny, std::move(h));
}

std::function<double(double, double)> RandomRelief(int waves, double min_wavelength, double max_wavelength,
                                                   std::mt19937_64* rng) {
  struct Wave {
    double kx, ky, phase, amplitude;
  };
  std::uniform_real_distribution<double> angle(0, 2 * std::numbers::pi), length(min_wavelength, max_wavelength),
      amp(0.5, 1.0);
  std::vector<Wave> w;
  double total = 0;
  for (int k = 0; k < waves; ++k) {
    const double a = angle(*rng), l = length(*rng);
    w.push_back(
        {2 * std::numbers::pi / l * std::cos(a), 2 * std::numbers::pi / l * std::sin(a), angle(*rng), amp(*rng)});
    total += w.back().amplitude;
  }
  return [w, total](double x, double y) {
    double h = 0;
    for (const Wave& v : w) h += v.amplitude * std::sin(v.kx * x + v.ky * y + v.phase);
    return total > 0 ? h / total : 0.0;
  };
}

void ScatterAlongEdges(const ArenaSize& arena, double near, double far, int count, std::mt19937_64* rng,
                       const std::function<void(double, double)>& make) {
  const double mid = 0.5 * (near + far);
  const double hx = 0.5 * arena.x + mid, hy = 0.5 * arena.y + mid;
  const double perimeter = 4 * (hx + hy);
  std::uniform_real_distribution<double> along(0, perimeter), out(near, far);
  for (int k = 0; k < count; ++k) {
    double s = along(*rng);
    const double d = out(*rng);
    // Walk the mid-line rectangle: +y side, -x side, -y side, +x side; then push the point to
    // its own offset d from the wall it faces.
    double x, y;
    if (s < 2 * hx) {
      x = -hx + s, y = 0.5 * arena.y + d;
    } else if ((s -= 2 * hx) < 2 * hy) {
      x = -0.5 * arena.x - d, y = hy - s;
    } else if ((s -= 2 * hy) < 2 * hx) {
      x = hx - s, y = -0.5 * arena.y - d;
    } else {
      s -= 2 * hx;
      x = 0.5 * arena.x + d, y = -hy + s;
    }
    make(x, y);
  }
}

void ScatterInBand(const ArenaSize& arena, double width, double density, double wall_gap, std::mt19937_64* rng,
                   const std::function<void(double, double)>& make) {
  if (width <= 0 || density <= 0) return;
  const double inner_x = std::max(0.0, arena.x - 2 * width), inner_y = std::max(0.0, arena.y - 2 * width);
  const double area = arena.x * arena.y - inner_x * inner_y;
  const int count = static_cast<int>(std::lround(density * area / 100.0));
  std::uniform_real_distribution<double> ux(-0.5 * arena.x + wall_gap, 0.5 * arena.x - wall_gap),
      uy(-0.5 * arena.y + wall_gap, 0.5 * arena.y - wall_gap);
  for (int placed = 0, tries = 0; placed < count && tries < 100000; ++tries) {
    const double x = ux(*rng), y = uy(*rng);
    if (std::abs(x) < 0.5 * inner_x && std::abs(y) < 0.5 * inner_y) continue;  // inside the band's hole
    make(x, y);
    ++placed;
  }
}

int EdgeCount(const ArenaSize& arena, const config::SceneryConfig& scenery, double spacing) {
  const double mid = 0.5 * (scenery.edge_near_m() + scenery.edge_far_m());
  return static_cast<int>(std::lround(2 * (arena.x + arena.y + 4 * mid) / spacing));
}

Primitive Standing(const Terrain& terrain, PrimitiveKind kind, double x, double y, const Eigen::Vector3d& size,
                   double yaw, double sink) {
  Primitive p{kind, PrimitiveRole::kScenery, {x, y, 0}, size, yaw};
  p.center.z() = terrain.LowestUnder(x, y, p.FootprintRadius()) - sink + 0.5 * size.z();
  return p;
}

}  // namespace cfsnav::actor::env
