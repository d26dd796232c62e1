// The SAC actor on top of the (shared, detached) conv features: its own encoder head ->
// latent z, then [z, goal, velocity] -> hidden -> hidden -> mean and log-std of a Gaussian over
// 3 actions; log-std squashed into [log_std_min, log_std_max]; the sample and the mean pass
// through tanh, with the log-prob correction. CFS masks sit where the spec puts them (default:
// on z and after the first hidden layer); with CFS disabled the same path runs without them.
// Forward is const and thread-safe; Backward accumulates gradients (one thread at a time).
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "common/policy/cfs_mask.h"
#include "common/policy/encoder_head.h"
#include "common/policy/policy_spec.h"

namespace cfsnav::policy {

// The deterministic mask of each CFS module at SetUpdate's update (the eps schedule's value), m
// per channel; empty where the spec puts no module. What an exported policy folds in.
struct CfsMasks {
  std::vector<float> latent, input, hidden1, hidden2;
};

struct GaussianActorActivations {
  EncoderHeadActivations head;
  CfsMaskCache latent_mask, input_mask, hidden1_mask, hidden2_mask;
  nn::Mat latent_out;            // z after its mask
  nn::Mat input, input_out;      // [z', goal, velocity], and after its mask
  nn::Mat hidden1, hidden1_out;  // post-ReLU, and after its mask
  nn::Mat hidden2, hidden2_out;
  nn::Mat head_out;            // [N, 2A]: mean | raw log-std
  nn::Mat log_std, noise, pi;  // pi = mean + noise * exp(log_std), before tanh
  nn::Mat mean_tanh, pi_tanh;  // the squashed mean and sample, in [-1, 1]
  nn::Mat log_pi;              // [N, 1], log-prob of pi_tanh
};

class GaussianActor {
 public:
  GaussianActor(const PolicySpec& spec, int feature_size);

  // features: conv trunk output; vec: [N, 6]; noise: [N, 3] standard normal draws, or null for
  // the deterministic policy (pi = mean, log_pi not computed). gate_rng: the noise of
  // hard-concrete CFS gates (the actor loss); null gives their deterministic masks.
  void Forward(const nn::Mat& features, const nn::Mat& vec, const nn::Mat* noise, GaussianActorActivations* acts,
               std::mt19937_64* gate_rng = nullptr) const;
  // From dL/d(pi_tanh) [N, 3] and dL/d(log_pi) [N, 1]: accumulates the actor's gradients
  // (encoder head, MLP, CFS, with the gradient of SparsityPenalty). The conv features get none:
  // SAC-AE detaches them for the actor.
  void Backward(const nn::Mat& features, const nn::Mat& vec, const GaussianActorActivations& acts,
                const nn::Mat& d_pi_tanh, const nn::Mat& d_log_pi);
  // The CFS modules' L0 penalties (hard-concrete gates with l0_weight), summed: part of the
  // actor loss.
  Scalar SparsityPenalty(const GaussianActorActivations& acts) const;
  // The eps schedule's update count for the coming forwards (CfsEpsAt); not concurrently with
  // Forward.
  void SetUpdate(int64_t update);

  // Per CFS module, in the order latent, input, hidden1, hidden2 (absent ones omitted): its
  // statistics from this forward and the latest Backward.
  std::vector<CfsMaskStats> MaskStats(const GaussianActorActivations& acts) const;
  CfsMasks DeterministicMasks() const;
  void Init(std::mt19937_64* rng);
  nn::ParameterList Parameters();

 private:
  PolicySpec spec_;
  EncoderHead head_;
  std::optional<CfsMask> latent_mask_, input_mask_, hidden1_mask_, hidden2_mask_;
  nn::Linear fc1_, fc2_, fc3_;
};

}  // namespace cfsnav::policy
