// uav: a quadrotor like the UAVs themselves (quadrotor.h), hovering at a random height inside
// the volume, yawed at random: the shape the policy has seen in training (the paper's Fig. 1).
#include "actor/env/obstacles/shapes.h"
#include "actor/env/quadrotor.h"

namespace cfsnav::actor::env {

Primitive UavObstacle::Make(const config::ObstacleSpec& spec, const Spot& at, const ArenaSize& arena,
                            std::mt19937_64* rng) const {
  const double span = DrawSize(spec, rng);
  const double z = DrawFloatingCentre(kQuadrotorHeightPerSpan * span, at, arena, rng);
  return Quadrotor({at.x, at.y, z}, span, DrawYaw(rng), PrimitiveRole::kObstacle);
}

}  // namespace cfsnav::actor::env
