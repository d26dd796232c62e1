#include "common/policy/policy_spec.h"

namespace cfsnav::policy {

nn::Precision PrecisionFromConfig(config::Precision precision) {
  return precision == config::BF16 ? nn::Precision::kBf16 : nn::Precision::kFp32;
}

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
  switch (cfs.gate()) {
    case config::CfsConfig::STRAIGHT_THROUGH:
      s.cfs.gate = CfsGate::kStraightThrough;
      break;
    case config::CfsConfig::HARD_CONCRETE:
      s.cfs.gate = CfsGate::kHardConcrete;
      break;
    default:
      s.cfs.gate = CfsGate::kPaper;
      break;
  }
  s.cfs.eps_start = cfs.eps_start();
  s.cfs.eps_anneal_updates = cfs.eps_anneal_updates();
  s.cfs.l0_weight = cfs.l0_weight();
  s.cfs.l0_anneal_updates = cfs.l0_anneal_updates();
  return s;
}

}  // namespace cfsnav::policy
