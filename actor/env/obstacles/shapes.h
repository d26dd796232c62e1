// The five obstacle shapes (one .cc each). See obstacles.h.
#pragma once

#include "actor/env/obstacles/obstacles.h"

namespace cfsnav::actor::env {

class CubeObstacle : public ObstacleShape {
 public:
  Primitive Make(const config::ObstacleSpec& spec, const Spot& at, const ArenaSize& arena,
                 std::mt19937_64* rng) const override;
};

class SphereObstacle : public ObstacleShape {
 public:
  Primitive Make(const config::ObstacleSpec& spec, const Spot& at, const ArenaSize& arena,
                 std::mt19937_64* rng) const override;
};

class TriangleObstacle : public ObstacleShape {
 public:
  Primitive Make(const config::ObstacleSpec& spec, const Spot& at, const ArenaSize& arena,
                 std::mt19937_64* rng) const override;
};

class CylinderObstacle : public ObstacleShape {
 public:
  Primitive Make(const config::ObstacleSpec& spec, const Spot& at, const ArenaSize& arena,
                 std::mt19937_64* rng) const override;
};

class UavObstacle : public ObstacleShape {
 public:
  Primitive Make(const config::ObstacleSpec& spec, const Spot& at, const ArenaSize& arena,
                 std::mt19937_64* rng) const override;
};

// Shared draws: a size in [min_size, max_size], a height in [min_height, max_height] capped at
// the arena, a centre height for a body of extent `size` floating inside the volume (at.altitude
// when given, moved to fit).
double DrawSize(const config::ObstacleSpec& spec, std::mt19937_64* rng);
double DrawHeight(const config::ObstacleSpec& spec, const ArenaSize& arena, std::mt19937_64* rng);
double DrawFloatingCentre(double size, const Spot& at, const ArenaSize& arena, std::mt19937_64* rng);
double DrawYaw(std::mt19937_64* rng);

}  // namespace cfsnav::actor::env
