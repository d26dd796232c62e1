#include "actor/env/scenes/scene.h"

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

Primitive Ground(const ArenaSize& arena) {
  const double span = 4.0 * std::max(arena.x, arena.y) + 200.0;
  return {PrimitiveKind::kBox, PrimitiveRole::kGround, {0, 0, -0.5}, {span, span, 1.0}, 0};
}

Geometry ArenaBoundary(const ArenaSize& a) {
  constexpr double t = 1.0;  // wall thickness
  const auto wall = [](Eigen::Vector3d c, Eigen::Vector3d s) {
    return Primitive{PrimitiveKind::kBox, PrimitiveRole::kBoundary, c, s, 0};
  };
  return {
      wall({0, 0, a.z + 0.5 * t}, {a.x + 2 * t, a.y + 2 * t, t}),  // ceiling
      wall({0.5 * (a.x + t), 0, 0.5 * a.z}, {t, a.y + 2 * t, a.z + 2 * t}),
      wall({-0.5 * (a.x + t), 0, 0.5 * a.z}, {t, a.y + 2 * t, a.z + 2 * t}),
      wall({0, 0.5 * (a.y + t), 0.5 * a.z}, {a.x + 2 * t, t, a.z + 2 * t}),
      wall({0, -0.5 * (a.y + t), 0.5 * a.z}, {a.x + 2 * t, t, a.z + 2 * t}),
  };
}

}  // namespace cfsnav::actor::env
