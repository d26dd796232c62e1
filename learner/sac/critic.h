// The double-Q critic of SAC-AE: its encoder head (on the conv trunk it shares with the actor)
// and two Q networks on [z, vector obs, action]. The learner holds an online and a target copy.
// Forward methods are const and thread-safe; Backward accumulates gradients (trainer thread).
#pragma once

#include <random>
#include <string>

#include "common/policy/encoder_head.h"
#include "common/policy/policy_spec.h"
#include "learner/sac/q_network.h"

namespace cfsnav::learner::sac {

struct CriticActivations {
  nn::Mat input;  // [z, vec, action]
  QActivations net1, net2;
  const nn::Mat& q1() const { return net1.q; }
  const nn::Mat& q2() const { return net2.q; }
};

class Critic {
 public:
  Critic(std::string name, const policy::PolicySpec& spec, int feature_size);

  policy::EncoderHead& head() { return head_; }
  const policy::EncoderHead& head() const { return head_; }

  void ForwardQ(const nn::Mat& latent, const nn::Mat& vec, const nn::Mat& action, CriticActivations* acts) const;
  // Writes dL/d(latent) and dL/d(action) for those not null.
  void BackwardQ(const CriticActivations& acts, const nn::Mat& dq1, const nn::Mat& dq2, nn::Mat* d_latent,
                 nn::Mat* d_action);

  void Init(std::mt19937_64* rng);
  nn::ParameterList Parameters();   // head, Q1, Q2
  nn::ParameterList QParameters();  // Q1, Q2

 private:
  int latent_dim_;
  policy::EncoderHead head_;
  QNetwork q1_, q2_;
};

}  // namespace cfsnav::learner::sac
