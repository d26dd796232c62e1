#include "common/policy/policy_spec.h"

namespace cfsnav::policy {

PolicySpec PolicySpecFromConfig(const config::Config& c) {
  PolicySpec s;
  s.observation = obs::ObservationSpec::FromConfig(c.camera());
  s.num_conv_layers = c.network().num_conv_layers();
  s.num_filters = c.network().num_filters();
  s.latent_dim = c.network().latent_dim();
  s.hidden_dim = c.network().hidden_dim();
  s.log_std_min = c.network().log_std_min();
  s.log_std_max = c.network().log_std_max();
  const auto& cfs = c.network().cfs();
  s.cfs = {cfs.enabled(),        cfs.eps(),        cfs.mlp_hidden(), cfs.init_weight(),   cfs.on_visual_latent(),
           cfs.on_actor_input(), cfs.on_hidden1(), cfs.on_hidden2(), cfs.all_open_start()};
  return s;
}

}  // namespace cfsnav::policy
