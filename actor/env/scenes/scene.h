// Scenes: the ground and scenery the paper trains and tests in. Each is one implementation of
// Scene (one file each). The playground (training) is flat and open; the test scenes put
// scenery where the UAVs fly: in an edge band just outside the flight volume's walls, and
// (forest, snow mountain) in a sparse inner band of the volume, on terrain of their own
// (grassland, snow mountain). config::SceneryConfig holds the sizes. MakeScene() picks by
// config. Immutable after construction; Background() is a pure function of its arguments.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>

#include "actor/env/geometry.h"
#include "config.pb.h"

namespace cfsnav::actor::env {

// The flight volume: x, y centred on 0, z from the local ground (the terrain under (x, y)) up
// to z above it. Metres.
struct ArenaSize {
  double x = 16, y = 16, z = 4;
};

class Scene {
 public:
  virtual ~Scene() = default;
  virtual const char* name() const = 0;
  // The flat ground slab first, then the terrain (when the scene has one), then the scenery
  // (role kScenery), built from the scene's seed.
  virtual Geometry Background(const ArenaSize& arena, const config::SceneryConfig& scenery, uint64_t seed) const = 0;
};

std::unique_ptr<Scene> MakeScene(config::EnvConfig::Scene scene);

// A flat ground slab under everything, its top at `top` (the terrain's lowest point or 0).
Primitive Ground(const ArenaSize& arena, double top = 0);
// The terrain as a primitive (role kGround; centre and size: its bounding box).
Primitive TerrainPrimitive(std::shared_ptr<const Terrain> terrain);
// The terrain of a background (a flat one when it has none).
std::shared_ptr<const Terrain> TerrainOf(const Geometry& background);

// Scatter helpers shared by the scenes; each calls make(x, y) per item.
// Edge band: `count` items around the walls, between `near` and `far` outside them (uniform
// along the band's mid-line, so corners get their share; with a larger near/far, the far view).
void ScatterAlongEdges(const ArenaSize& arena, double near, double far, int count, std::mt19937_64* rng,
                       const std::function<void(double, double)>& make);
// Inner band: items uniform over the outer `width` of the volume (inside the walls), `density`
// per 100 m^2 of it, at least `wall_gap` from the walls.
void ScatterInBand(const ArenaSize& arena, double width, double density, double wall_gap, std::mt19937_64* rng,
                   const std::function<void(double, double)>& make);
// A terrain from a height function: 2 m cells over the square the cameras can see from the
// volume (the arena and 24 m beyond its walls), blended to 0 over its outer 3 m so that it
// meets the slab.
std::shared_ptr<const Terrain> SampleTerrain(const ArenaSize& arena,
                                             const std::function<double(double, double)>& height);
// Smooth random relief in [-1, 1]: a sum of `waves` plane waves with wavelengths in
// [min_wavelength, max_wavelength] metres.
std::function<double(double, double)> RandomRelief(int waves, double min_wavelength, double max_wavelength,
                                                   std::mt19937_64* rng);
// A slope beyond the walls: 0 up to `start` metres out, then rising steeply and levelling off
// at `height` `reach` metres further out (1 - (1 - t)^2, t the way through the rise).
double Slope(double beyond_wall, double start, double reach, double height);
// How far (x, y) lies outside the walls (Chebyshev distance to the volume; <= 0 inside).
double OutsideWalls(const ArenaSize& arena, double x, double y);
// How many edge items the band's mid-line perimeter holds at `spacing`.
int EdgeCount(const ArenaSize& arena, const config::SceneryConfig& scenery, double spacing);
// A primitive standing on the terrain at (x, y): its base at the lowest terrain height under
// its footprint, sunk by `sink` so that no gap shows on slopes.
Primitive Standing(const Terrain& terrain, PrimitiveKind kind, double x, double y, const Eigen::Vector3d& size,
                   double yaw = 0, double sink = 0.05);

}  // namespace cfsnav::actor::env
