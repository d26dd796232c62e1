// The four scene implementations (one .cc each). See scene.h.
#pragma once

#include <cmath>
#include <random>

#include "actor/env/scenes/scene.h"

namespace cfsnav::actor::env {

class PlaygroundScene : public Scene {
 public:
  const char* name() const override;
  Geometry Background(const ArenaSize& arena, uint64_t seed) const override;
};

class GrasslandScene : public Scene {
 public:
  const char* name() const override;
  Geometry Background(const ArenaSize& arena, uint64_t seed) const override;
};

class SnowMountainScene : public Scene {
 public:
  const char* name() const override;
  Geometry Background(const ArenaSize& arena, uint64_t seed) const override;
};

class ForestScene : public Scene {
 public:
  const char* name() const override;
  Geometry Background(const ArenaSize& arena, uint64_t seed) const override;
};

// Places `count` items on a ring between inner and outer radius (metres) around the arena,
// calling make(x, y, rng) for each: shared by the scenes that scatter things around.
template <typename Make>
void Scatter(int count, double inner, double outer, std::mt19937_64* rng, Make make) {
  std::uniform_real_distribution<double> angle(0.0, 2.0 * 3.14159265358979323846);
  std::uniform_real_distribution<double> radius01(0.0, 1.0);
  for (int i = 0; i < count; ++i) {
    const double a = angle(*rng);
    // Uniform over the ring's area.
    const double r = std::sqrt(inner * inner + radius01(*rng) * (outer * outer - inner * inner));
    make(r * std::cos(a), r * std::sin(a), rng);
  }
}

}  // namespace cfsnav::actor::env
