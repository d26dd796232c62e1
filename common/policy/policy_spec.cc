#include "common/policy/policy_spec.h"

#include <set>

#include <spdlog/spdlog.h>

#include "common/util/mutex.h"

namespace cfsnav::policy {
namespace {

// The fields whose fallback this process said (ResolvePrecision): an evaluation resolves
// actor.precision per scenario, and its forked workers inherit what was said before them.
Mutex fallback_mu;
std::set<std::string> fallback_said CFSNAV_GUARDED_BY(fallback_mu);

}  // namespace

nn::Precision PrecisionFromConfig(config::Precision precision) {
  return precision == config::BF16 ? nn::Precision::kBf16 : nn::Precision::kFp32;
}

nn::Precision ResolvePrecision(config::Precision asked, const std::string& field) {
  const nn::PrecisionChoice choice = nn::ChoosePrecision(PrecisionFromConfig(asked));
  if (!choice.fallback.empty()) {
    MutexLock lock(&fallback_mu);
    if (fallback_said.insert(field).second) spdlog::warn("{}: {}", field, choice.fallback);
  }
  return choice.precision;
}

PolicySpec ActorPolicySpec(const config::Config& config) {
  PolicySpec s = PolicySpecFromConfig(config);
  s.precision = ResolvePrecision(config.actor().precision(), "actor.precision");
  return s;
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
