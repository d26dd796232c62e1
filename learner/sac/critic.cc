#include "learner/sac/critic.h"

namespace cfsnav::learner::sac {

Critic::Critic(std::string name, const policy::PolicySpec& spec, int feature_size)
    : latent_dim_(spec.latent_dim),
      head_(name + ".head", feature_size, spec.latent_dim, spec.precision),
      q1_(name + ".q1", spec.latent_dim + policy::kVectorObsDim + policy::kActionDim, spec.hidden_dim, spec.precision),
      q2_(name + ".q2", spec.latent_dim + policy::kVectorObsDim + policy::kActionDim, spec.hidden_dim, spec.precision) {
}

void Critic::ForwardQ(const nn::Mat& latent, const nn::Mat& vec, const nn::Mat& action, CriticActivations* a) const {
  a->input.resize(latent.rows(), latent.cols() + vec.cols() + action.cols());
  a->input << latent, vec, action;
  q1_.Forward(a->input, &a->net1);
  q2_.Forward(a->input, &a->net2);
}

void Critic::BackwardQ(const CriticActivations& a, const nn::Mat& dq1, const nn::Mat& dq2, nn::Mat* d_latent,
                       nn::Mat* d_action) {
  nn::Mat d_in1, d_in2;
  q1_.Backward(a.input, a.net1, dq1, &d_in1);
  q2_.Backward(a.input, a.net2, dq2, &d_in2);
  d_in1 += d_in2;
  if (d_latent != nullptr) *d_latent = d_in1.leftCols(latent_dim_);
  if (d_action != nullptr) *d_action = d_in1.rightCols(policy::kActionDim);
}

void Critic::Init(std::mt19937_64* rng) {
  head_.Init(rng);
  q1_.Init(rng);
  q2_.Init(rng);
}

nn::ParameterList Critic::Parameters() {
  nn::ParameterList out = head_.Parameters();
  nn::Append(QParameters(), &out);
  return out;
}

nn::ParameterList Critic::QParameters() {
  nn::ParameterList out = q1_.Parameters();
  nn::Append(q2_.Parameters(), &out);
  return out;
}

}  // namespace cfsnav::learner::sac
