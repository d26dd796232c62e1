// The learner's model and its SAC+RAE+CFS update (SAC-AE structure):
//
//   batch --> critic:  target = r + gamma * not_done * (min Q_targ(s', a') - alpha log pi(a'|s'))
//         |            loss (Q1 - target)^2 + (Q2 - target)^2 (or 2 x Huber) trains conv
//         |            trunk + critic; its gradient optionally clipped to a global norm
//         |   [trunk + critic head re-encode s once; shared by the two losses below]
//         +-> actor:   every actor_update_every: alpha log pi - min Q (conv features detached)
//         |            trains the actor's head, MLP and CFS masks; then the temperature
//         +-> targets: every target_update_every: soft update (Q tau, encoder tau)
//         +-> RAE:     MSE(decoder(z), preprocessed s) + lambda_z 0.5||z||^2 trains trunk +
//                      critic head (its own Adam) and the decoder (Adam with L2 decay)
//   with policy_average_tau > 0, at the end of each update that trained the actor: a Polyak
//   average of the policy (trunk + actor), which checkpoints hold for evaluation
//
// Versus pytorch_sac_ae the order and every gradient are the same; the only change is that the
// encoding of s after the critic step is computed once for the actor and RAE losses (the
// weights do not change between them), saving one or two conv-trunk forwards per update.
// With fused_encoder_update, s is encoded once before the critic step and that encoding serves
// the critic, RAE and actor losses; the critic and RAE gradients of the encoder are summed into
// one backward pass and one step of the critic's Adam.
// The conv trunk is shared by the critic and the actor (tied weights) and is part of the policy
// broadcast (PolicyParameters()).
// Not thread-safe: the trainer thread owns the agent.
#pragma once

#include <cstdint>
#include <random>
#include <utility>

#include "checkpoint.pb.h"
#include "common/nn/adam.h"
#include "common/policy/conv_trunk.h"
#include "common/policy/gaussian_actor.h"
#include "common/policy/policy.h"
#include "common/policy/policy_spec.h"
#include "config.pb.h"
#include "learner/sac/batch.h"
#include "learner/sac/critic.h"
#include "learner/sac/decoder.h"

namespace cfsnav::learner::sac {

using nn::Scalar;

struct SacOptions {
  int batch_size = 128;
  float discount = 0.99f;
  float critic_lr = 1e-3f, critic_beta1 = 0.9f, critic_tau = 0.01f, encoder_tau = 0.05f;
  float actor_lr = 1e-3f, actor_beta1 = 0.9f;
  int actor_update_every = 2, target_update_every = 2;
  float init_temperature = 0.1f, temperature_lr = 1e-4f, temperature_beta1 = 0.5f;
  float target_entropy = -3.0f;
  float encoder_lr = 1e-3f, decoder_lr = 1e-3f;
  float decoder_latent_lambda = 1e-6f, decoder_weight_decay = 1e-7f;
  int reconstruction_bits = 5;
  bool fused_encoder_update = false;  // see config.proto, sac.fused_encoder_update
  int lr_decay_updates = 0;           // see config.proto: 0 = constant learning rates
  float final_lr_fraction = 0.1f;
  bool huber_critic_loss = false;  // see config.proto, sac.critic_loss: false = MSE
  float huber_delta = 1.0f;
  float critic_grad_clip_norm = 0.0f;              // 0 = no clip
  float policy_average_tau = 0.0f;                 // see config.proto: 0 = checkpoints hold the trained policy
  nn::Precision precision = nn::Precision::kFp32;  // asked for: SacAgent::precision() says what runs
};

// The factor on the configured learning rates before update `update` (counted from 0): 1
// without decay, linear down to final_lr_fraction at lr_decay_updates, constant after.
double LearningRateScale(const SacOptions& options, int64_t update);

SacOptions SacOptionsFromConfig(const config::Config& config);

struct ActorDiagnostics {
  double log_std_mean = 0, saturated_fraction = 0;
  std::vector<double> mean_action;  // per action dimension
};

struct UpdateMetrics {
  int64_t update = 0;
  double critic_loss = 0, q_mean = 0, target_q_mean = 0;
  // Global L2 norm of the critic optimiser's gradient before any clip (sac.critic_grad_clip_norm).
  double critic_grad_norm = 0;
  bool actor_updated = false;
  double actor_loss = 0, alpha_loss = 0, alpha = 0, entropy = 0;
  double reconstruction_loss = 0;
  double lr_scale = 1;  // LearningRateScale of this update
  // Each CFS module's statistics at the latest actor update (zero fraction, gate quantiles,
  // channels with a gradient, opened and closed since the start), and the eps in force.
  std::vector<policy::CfsMaskStats> cfs_masks;
  double cfs_eps = 0;
  // What the actor's Gaussian does on this batch (at its update): the mean log-std, the share of
  // mean-action components tanh-saturated (|tanh(mean)| > 0.99), and the mean of each action's
  // squashed mean (forward, climb, yaw: a policy that slows to a stall shows in the first).
  ActorDiagnostics actor;
};

// s encoded by the online trunk and critic head (after the critic step).
struct SharedEncoding {
  policy::ConvTrunkActivations conv;
  policy::EncoderHeadActivations head;
};

class SacAgent {
 public:
  SacAgent(const policy::PolicySpec& spec, const SacOptions& options, uint64_t seed);

  // One full update: critic, (actor + temperature), (targets), RAE. Draws its noise from the
  // agent's own generator, seeded at construction.
  UpdateMetrics Update(const Batch& batch);

  // The pieces of Update(), public for the gradient checks. Each *AndGrad zeroes the gradients
  // of the parameters it trains, then leaves dLoss/dparam in them; none steps an optimiser.
  // target_q: r + gamma * not_done * V_targ(s'), with policy noise `noise` [B, 3].
  nn::Mat TargetQ(const Batch& batch, const nn::Mat& noise) const;
  void Encode(const nn::Mat& frames, SharedEncoding* enc) const;
  double CriticLossAndGrad(const Batch& batch, const nn::Mat& target_q, double* q_mean);
  // Scales the gradients in the critic optimiser's parameters down to sac.critic_grad_clip_norm
  // when their global L2 norm is above it (no clip at 0); returns the norm before.
  double ClipCriticGradient();
  // The fused form: critic loss + RAE loss from one encoding; returns both.
  std::pair<double, double> CriticAndReconstructionLossAndGrad(const SharedEncoding& enc, const Batch& batch,
                                                               const nn::Mat& target_q, double* q_mean);
  // Returns the actor loss; *log_pi_mean gets mean log pi (for the temperature loss).
  // The loss includes the CFS modules' L0 penalties (hard-concrete gates). gate_rng: the
  // hard-concrete gates' noise; null gives their deterministic masks.
  double ActorLossAndGrad(const SharedEncoding& enc, const Batch& batch, const nn::Mat& noise, double* log_pi_mean,
                          std::vector<policy::CfsMaskStats>* mask_stats, ActorDiagnostics* diagnostics = nullptr,
                          std::mt19937_64* gate_rng = nullptr);
  // Temperature loss mean(alpha * (-log pi - target_entropy)); its gradient in log_alpha.grad.
  double TemperatureLossAndGrad(double log_pi_mean);
  double ReconstructionLossAndGrad(const SharedEncoding& enc, const Batch& batch);
  // The RAE target: frames quantised to reconstruction_bits as SAC-AE's preprocess_obs, in
  // [-0.5, 0.5), NHWC to match the decoder.
  nn::Mat ReconstructionTarget(const nn::Mat& frames) const;

  // The whole learner state for a checkpoint: every network (targets included), log_alpha,
  // each optimiser's moments and step count, the update count and the noise generator; and
  // EvaluatedPolicy() as the payload's `policy`.
  void SaveState(checkpoint::Payload* out);
  // The inverse. Names and shapes are checked first, so a mismatched checkpoint is refused with
  // an error naming the first differing tensor and changes nothing. With policy averaging the
  // average goes on from the payload's `policy`.
  Status LoadState(const checkpoint::Payload& in);
  // The policy to evaluate, flat in PolicyParameters() order: the Polyak average with
  // policy_average_tau > 0, else the trained policy.
  std::vector<float> EvaluatedPolicy();

  policy::ConvTrunk& trunk() { return trunk_; }
  policy::GaussianActor& actor() { return actor_; }
  Critic& critic() { return critic_; }
  Decoder& decoder() { return decoder_; }
  nn::Parameter& log_alpha() { return log_alpha_; }
  nn::ParameterList PolicyParameters() { return policy::PolicyParameters(&trunk_, &actor_); }
  double alpha() const;
  int64_t updates() const { return updates_; }
  const policy::PolicySpec& spec() const { return spec_; }
  // The precision the networks compute in: options.precision, or float32 with the reason.
  const nn::PrecisionChoice& precision() const { return precision_; }

 private:
  nn::Mat DrawNoise(int rows);
  nn::ParameterList AllParameters();
  std::vector<std::pair<const char*, nn::Adam*>> Optimizers();
  // Loss terms: gradients into their own heads (Q networks, decoder) and dL/dz out; the
  // encoder is back-propagated separately (BackwardEncoder) so that terms can share it.
  double CriticTerm(const SharedEncoding& enc, const Batch& batch, const nn::Mat& target_q, double* q_mean,
                    nn::Mat* d_latent);
  double ReconstructionTerm(const SharedEncoding& enc, const Batch& batch, nn::Mat* d_latent);
  void BackwardEncoder(const SharedEncoding& enc, const Batch& batch, const nn::Mat& d_latent);
  void ActorAndTemperatureStep(const SharedEncoding& enc, const Batch& batch, UpdateMetrics* m);
  void TargetStep();

  nn::PrecisionChoice precision_;  // before spec_, which computes in it
  policy::PolicySpec spec_;
  SacOptions options_;
  std::mt19937_64 rng_;
  policy::ConvTrunk trunk_, target_trunk_;
  Critic critic_, target_critic_;
  policy::GaussianActor actor_;
  Decoder decoder_;
  nn::Parameter log_alpha_{"log_alpha", 1, 1};
  nn::Adam critic_adam_, actor_adam_, alpha_adam_, encoder_adam_, decoder_adam_;
  int64_t updates_ = 0;
  std::vector<policy::CfsMaskStats> last_masks_;  // of the latest actor update
  std::vector<float> averaged_policy_;            // flat, PolicyParameters() order; empty without averaging
  ActorDiagnostics last_actor_;                   // of the latest actor update
};

}  // namespace cfsnav::learner::sac
