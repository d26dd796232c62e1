// The shapes and constants of the networks, derived once from the config; everything that
// builds a network (actor processes, the learner, tests, benchmarks) starts from a PolicySpec.
// A value type; the functions are thread-safe.
#pragma once

#include <string>

#include "common/nn/bf16.h"
#include "common/obs/observation_spec.h"
#include "config.pb.h"

namespace cfsnav::policy {

using obs::kActionDim;
using obs::kVectorObsDim;

// The gate a CFS module computes its mask with (config.proto, CfsConfig.Gate).
enum class CfsGate { kPaper, kStraightThrough, kHardConcrete };

struct CfsSpec {
  bool enabled = true;
  float eps = 1e-8f;
  int mlp_hidden = 64;
  float init_weight = 1.0f;
  bool on_visual_latent = true;
  bool on_actor_input = false;
  bool on_hidden1 = true;
  bool on_hidden2 = false;
  bool all_open_start = false;  // every channel starts open (config.proto, CfsConfig)
  CfsGate gate = CfsGate::kPaper;
  float eps_start = 0.0f;  // 0: no eps schedule
  int eps_anneal_updates = 0;
  float l0_weight = 0.0f;     // kHardConcrete's sparsity penalty
  int l0_anneal_updates = 0;  // 0: no L0 schedule
};

struct PolicySpec {
  obs::ObservationSpec observation;  // the image the conv trunk reads: frames x height x width
  int num_conv_layers = 4;
  int num_filters = 32;
  int latent_dim = 50;
  int hidden_dim = 1024;
  float log_std_min = -10.0f;
  float log_std_max = 2.0f;
  CfsSpec cfs;
  // What the layers compute in (nn/bf16.h), already what the CPU can: ResolvePrecision, or
  // ChoosePrecision's choice. Set once here; the networks take it when they are built.
  nn::Precision precision = nn::Precision::kFp32;
};

// The config's networks, in float32.
PolicySpec PolicySpecFromConfig(const config::Config& config);
// The same computing in actor.precision where the CPU can (an actor's and an evaluation's policy).
PolicySpec ActorPolicySpec(const config::Config& config);
// sac.precision's and actor.precision's value as the layers' enum.
nn::Precision PrecisionFromConfig(config::Precision precision);
// `asked` (the value of the config field named `field`) as this CPU can compute it: the one
// place a fallback is said, once per process and field ("sac.precision: <why>" on the log).
nn::Precision ResolvePrecision(config::Precision asked, const std::string& field);

}  // namespace cfsnav::policy
