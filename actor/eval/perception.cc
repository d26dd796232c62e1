#include "actor/eval/perception.h"

#include <algorithm>
#include <cmath>

#include "actor/env/scenario.h"
#include "common/policy/policy.h"

namespace cfsnav::actor::eval {

float Reaction::change() const {
  float largest = 0;
  for (int d = 0; d < 3; ++d) largest = std::max(largest, std::abs(with[d] - alone[d]));
  return largest;
}

Expected<std::vector<Reaction>> MeasureReaction(const config::Config& config,
                                                const checkpoint::CheckpointPolicy& checkpoint,
                                                std::span<const double> distances, const env::CameraFactory& cameras,
                                                std::vector<float>* approach) {
  policy::Policy policy(policy::PolicySpecFromConfig(config));
  CFSNAV_RETURN_IF_ERROR(policy.LoadFlat(checkpoint.policy, checkpoint.fingerprint, checkpoint.updates));
  std::vector<Reaction> out;
  for (const double d : distances) {
    Reaction r;
    r.distance = d;
    std::vector<Eigen::Vector3d> pose;
    for (const int uavs : {2, 1}) {
      config::Config cfg = config;
      CFSNAV_RETURN_IF_ERROR(env::ApplyScenario("playground/circle/lockstep/uavs:" + std::to_string(uavs), &cfg));
      cfg.mutable_env()->set_circle_radius(static_cast<float>(0.5 * d));
      CFSNAV_ASSIGN_OR_RETURN(auto world, env::SwarmEnv::Create(cfg, cfg.seed(), cameras));
      CFSNAV_RETURN_IF_ERROR(world->Reset(cfg.seed()));
      // The same seed draws the same rotation of the circle: UAV 0 stands where it stood.
      pose.push_back(world->uavs()[0].position);
      if (pose.size() == 2 && (pose[0] - pose[1]).norm() > 1e-9) {
        return Internal("the one-UAV circle put UAV 0 elsewhere than the two-UAV one");
      }
      std::vector<float> actions;
      policy.ActOnSwarm(world->frames(), world->vector_obs(), world->num_uavs(), true, nullptr, &actions);
      std::copy_n(actions.begin(), 3, (uavs == 2 ? r.with : r.alone).begin());
      if (uavs == 2 && approach != nullptr) {
        const std::size_t pixels = world->spec().observation.Pixels();
        const float* newest = &world->frames()[(world->spec().observation.frames - 1) * pixels];
        approach->insert(approach->end(), newest, newest + pixels);
      }
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace cfsnav::actor::eval
