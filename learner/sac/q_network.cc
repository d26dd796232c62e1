#include "learner/sac/q_network.h"

#include "common/nn/activations.h"
#include "common/nn/init.h"

namespace cfsnav::learner::sac {

QNetwork::QNetwork(std::string name, int input_dim, int hidden_dim, nn::Precision precision)
    : fc1_(name + ".fc1", input_dim, hidden_dim),
      fc2_(name + ".fc2", hidden_dim, hidden_dim),
      fc3_(name + ".fc3", hidden_dim, 1) {
  for (nn::Linear* fc : {&fc1_, &fc2_, &fc3_}) fc->set_precision(precision);
}

void QNetwork::Forward(const nn::Mat& input, QActivations* a) const {
  fc1_.Forward(input, &a->hidden1);
  nn::ReluInPlace(&a->hidden1);
  fc2_.Forward(a->hidden1, &a->hidden2);
  nn::ReluInPlace(&a->hidden2);
  fc3_.Forward(a->hidden2, &a->q);
}

void QNetwork::Backward(const nn::Mat& input, const QActivations& a, const nn::Mat& dq, nn::Mat* d_input) {
  nn::Mat d2, d1;
  fc3_.Backward(a.hidden2, dq, &d2);
  nn::ReluBackwardInPlace(a.hidden2, &d2);
  fc2_.Backward(a.hidden1, d2, &d1);
  nn::ReluBackwardInPlace(a.hidden1, &d1);
  fc1_.Backward(input, d1, d_input);
}

void QNetwork::Init(std::mt19937_64* rng) {
  for (auto* fc : {&fc1_, &fc2_, &fc3_}) nn::InitOrthogonal(&fc->weight(), &fc->bias(), rng);
}

nn::ParameterList QNetwork::Parameters() {
  nn::ParameterList out;
  for (auto* fc : {&fc1_, &fc2_, &fc3_}) {
    nn::Append(fc->Parameters(), &out);
  }
  return out;
}

}  // namespace cfsnav::learner::sac
