#include "learner/sac/sac_agent.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <tuple>

namespace cfsnav::learner::sac {

using nn::Concat;
SacOptions SacOptionsFromConfig(const config::Config& c) {
  const auto& s = c.sac();
  SacOptions o;
  o.batch_size = s.batch_size();
  o.discount = s.discount();
  o.critic_lr = s.critic_lr();
  o.critic_beta1 = s.critic_beta1();
  o.critic_tau = s.critic_tau();
  o.encoder_tau = s.encoder_tau();
  o.actor_lr = s.actor_lr();
  o.actor_beta1 = s.actor_beta1();
  o.actor_update_every = s.actor_update_every();
  o.target_update_every = s.target_update_every();
  o.init_temperature = s.init_temperature();
  o.temperature_lr = s.temperature_lr();
  o.temperature_beta1 = s.temperature_beta1();
  o.target_entropy = s.target_entropy();
  o.encoder_lr = s.encoder_lr();
  o.decoder_lr = s.decoder_lr();
  o.decoder_latent_lambda = s.decoder_latent_lambda();
  o.decoder_weight_decay = s.decoder_weight_decay();
  o.reconstruction_bits = s.reconstruction_bits();
  o.fused_encoder_update = s.fused_encoder_update();
  o.lr_decay_updates = s.lr_decay_updates();
  o.final_lr_fraction = s.final_lr_fraction();
  o.huber_critic_loss = s.critic_loss() == config::SacConfig::HUBER;
  o.huber_delta = s.huber_delta();
  o.critic_grad_clip_norm = s.critic_grad_clip_norm();
  o.precision = policy::ResolvePrecision(s.precision(), "sac.precision");
  o.policy_average_tau = s.policy_average_tau();
  return o;
}

namespace {

policy::PolicySpec ComputingIn(policy::PolicySpec spec, nn::Precision precision) {
  spec.precision = precision;
  return spec;
}

}  // namespace

double LearningRateScale(const SacOptions& o, int64_t update) {
  if (o.lr_decay_updates <= 0) return 1.0;
  const double progress = std::min(1.0, static_cast<double>(update) / o.lr_decay_updates);
  return 1.0 - progress * (1.0 - o.final_lr_fraction);
}

SacAgent::SacAgent(const policy::PolicySpec& spec, const SacOptions& o, uint64_t seed)
    : precision_(nn::ChoosePrecision(o.precision)),
      spec_(ComputingIn(spec, precision_.precision)),
      options_(o),
      rng_(seed),
      trunk_("encoder", spec_.observation.frames, spec_.observation.height, spec_.observation.width,
             spec_.num_conv_layers, spec_.num_filters, spec_.precision),
      target_trunk_("target_encoder", spec_.observation.frames, spec_.observation.height, spec_.observation.width,
                    spec_.num_conv_layers, spec_.num_filters, spec_.precision),
      critic_("critic", spec_, trunk_.feature_size()),
      target_critic_("target_critic", spec_, trunk_.feature_size()),
      actor_(spec_, trunk_.feature_size()),
      decoder_(spec_, trunk_.output_shape()),
      critic_adam_(Concat(trunk_.Parameters(), critic_.Parameters()), {.lr = o.critic_lr, .beta1 = o.critic_beta1}),
      actor_adam_(actor_.Parameters(), {.lr = o.actor_lr, .beta1 = o.actor_beta1}),
      alpha_adam_({&log_alpha_}, {.lr = o.temperature_lr, .beta1 = o.temperature_beta1}),
      encoder_adam_(Concat(trunk_.Parameters(), critic_.head().Parameters()), {.lr = o.encoder_lr}),
      decoder_adam_(decoder_.Parameters(), {.lr = o.decoder_lr, .weight_decay = o.decoder_weight_decay}) {
  trunk_.Init(&rng_);
  critic_.Init(&rng_);
  actor_.Init(&rng_);
  decoder_.Init(&rng_);
  nn::CopyValues(trunk_.Parameters(), target_trunk_.Parameters());
  nn::CopyValues(critic_.Parameters(), target_critic_.Parameters());
  log_alpha_.value(0, 0) = std::log(o.init_temperature);
  if (o.policy_average_tau > 0) nn::FlattenValues(PolicyParameters(), &averaged_policy_);
}

double SacAgent::alpha() const { return std::exp(static_cast<double>(log_alpha_.value(0, 0))); }

nn::Mat SacAgent::DrawNoise(int rows) {
  std::normal_distribution<Scalar> normal(Scalar(0.0), Scalar(1.0));
  nn::Mat noise(rows, policy::kActionDim);
  for (Eigen::Index i = 0; i < noise.size(); ++i) noise.data()[i] = normal(rng_);
  return noise;
}

nn::Mat SacAgent::TargetQ(const Batch& b, const nn::Mat& noise) const {
  policy::ConvTrunkActivations next_conv, target_conv;
  trunk_.Forward(b.next_frames, &next_conv);
  policy::GaussianActorActivations next_act;
  actor_.Forward(next_conv.features(), b.next_vec, &noise, &next_act);
  target_trunk_.Forward(b.next_frames, &target_conv);
  policy::EncoderHeadActivations target_head;
  target_critic_.head().Forward(target_conv.features(), &target_head);
  CriticActivations tq;
  target_critic_.ForwardQ(target_head.latent, b.next_vec, next_act.pi_tanh, &tq);
  const auto alpha = static_cast<Scalar>(this->alpha());
  const nn::Mat target_v = tq.q1().cwiseMin(tq.q2()) - alpha * next_act.log_pi;
  return b.reward.array() + options_.discount * b.not_done.array() * target_v.array();
}

double SacAgent::CriticTerm(const SharedEncoding& enc, const Batch& b, const nn::Mat& target_q, double* q_mean,
                            nn::Mat* d_latent) {
  CriticActivations q;
  critic_.ForwardQ(enc.head.latent, b.vec, b.action, &q);
  const nn::Mat e1 = q.q1() - target_q, e2 = q.q2() - target_q;
  const double n = b.size();
  if (q_mean != nullptr) *q_mean = q.q1().cast<double>().mean();
  if (!options_.huber_critic_loss) {
    critic_.BackwardQ(q, (2.0 / n) * e1, (2.0 / n) * e2, d_latent, nullptr);
    return (e1.cast<double>().squaredNorm() + e2.cast<double>().squaredNorm()) / n;
  }
  // 2 x Huber: e^2 within delta (the MSE's value and gradient), 2 delta |e| - delta^2 beyond.
  const Scalar delta = options_.huber_delta;
  const auto clipped = [&](const nn::Mat& e) -> nn::Mat { return e.cwiseMax(-delta).cwiseMin(delta); };
  const auto loss = [&](const nn::Mat& e) {
    const double d = delta;
    double sum = 0;
    for (Eigen::Index i = 0; i < e.size(); ++i) {
      const double a = std::abs(static_cast<double>(e.data()[i]));
      sum += a <= d ? a * a : 2.0 * d * a - d * d;
    }
    return sum;
  };
  critic_.BackwardQ(q, (2.0 / n) * clipped(e1), (2.0 / n) * clipped(e2), d_latent, nullptr);
  return (loss(e1) + loss(e2)) / n;
}

double SacAgent::ClipCriticGradient() {
  const double norm = nn::GradNorm(critic_adam_.parameters());
  const double max_norm = options_.critic_grad_clip_norm;
  if (max_norm > 0 && norm > max_norm) nn::ScaleGrads(critic_adam_.parameters(), static_cast<Scalar>(max_norm / norm));
  return norm;
}

void SacAgent::BackwardEncoder(const SharedEncoding& enc, const Batch& b, const nn::Mat& d_latent) {
  nn::Mat d_features;
  critic_.head().Backward(enc.conv.features(), enc.head, d_latent, &d_features);
  trunk_.Backward(b.frames, enc.conv, d_features);
}

double SacAgent::CriticLossAndGrad(const Batch& b, const nn::Mat& target_q, double* q_mean) {
  nn::ZeroGrad(critic_adam_.parameters());
  SharedEncoding enc;
  Encode(b.frames, &enc);
  nn::Mat d_latent;
  const double loss = CriticTerm(enc, b, target_q, q_mean, &d_latent);
  BackwardEncoder(enc, b, d_latent);
  return loss;
}

std::pair<double, double> SacAgent::CriticAndReconstructionLossAndGrad(const SharedEncoding& enc, const Batch& b,
                                                                       const nn::Mat& target_q, double* q_mean) {
  nn::ZeroGrad(critic_adam_.parameters());
  nn::ZeroGrad(decoder_adam_.parameters());
  nn::Mat d_critic, d_rae;
  const double critic = CriticTerm(enc, b, target_q, q_mean, &d_critic);
  const double rae = ReconstructionTerm(enc, b, &d_rae);
  BackwardEncoder(enc, b, d_critic + d_rae);
  return {critic, rae};
}

void SacAgent::Encode(const nn::Mat& frames, SharedEncoding* enc) const {
  trunk_.Forward(frames, &enc->conv);
  critic_.head().Forward(enc->conv.features(), &enc->head);
}

double SacAgent::ActorLossAndGrad(const SharedEncoding& enc, const Batch& b, const nn::Mat& noise, double* log_pi_mean,
                                  std::vector<policy::CfsMaskStats>* mask_stats, ActorDiagnostics* diagnostics,
                                  std::mt19937_64* gate_rng) {
  nn::ZeroGrad(actor_adam_.parameters());
  policy::GaussianActorActivations act;
  actor_.Forward(enc.conv.features(), b.vec, &noise, &act, gate_rng);
  CriticActivations q;
  critic_.ForwardQ(enc.head.latent, b.vec, act.pi_tanh, &q);
  const auto alpha = static_cast<Scalar>(this->alpha());
  const double n = b.size();
  const nn::Mat min_q = q.q1().cwiseMin(q.q2());
  const double loss = (alpha * act.log_pi - min_q).cast<double>().sum() / n + actor_.SparsityPenalty(act);
  *log_pi_mean = act.log_pi.cast<double>().mean();
  if (diagnostics != nullptr) {
    diagnostics->log_std_mean = act.log_std.cast<double>().mean();
    diagnostics->saturated_fraction = static_cast<double>((act.mean_tanh.array().abs() > Scalar(0.99)).count()) /
                                      static_cast<double>(act.mean_tanh.size());
    diagnostics->mean_action.resize(static_cast<std::size_t>(act.mean_tanh.cols()));
    for (Eigen::Index a = 0; a < act.mean_tanh.cols(); ++a) {
      diagnostics->mean_action[static_cast<std::size_t>(a)] = act.mean_tanh.col(a).cast<double>().mean();
    }
  }
  // d(-min Q)/dQ_i goes to whichever Q is smaller, row by row. Only the action's gradient is
  // used: the critic's own gradients from this pass are discarded (zeroed before its next
  // loss), as SAC-AE's critic is not trained by the actor loss.
  const nn::Mat dq1 =
      (q.q1().array() <= q.q2().array()).select(nn::Mat::Constant(b.size(), 1, -Scalar(1.0) / n), Scalar(0.0));
  const nn::Mat dq2 =
      (q.q1().array() > q.q2().array()).select(nn::Mat::Constant(b.size(), 1, -Scalar(1.0) / n), Scalar(0.0));
  nn::Mat d_action;
  critic_.BackwardQ(q, dq1, dq2, nullptr, &d_action);
  const nn::Mat d_log_pi = nn::Mat::Constant(b.size(), 1, static_cast<Scalar>(alpha / n));
  actor_.Backward(enc.conv.features(), b.vec, act, d_action, d_log_pi);
  if (mask_stats != nullptr) *mask_stats = actor_.MaskStats(act);
  return loss;
}

double SacAgent::TemperatureLossAndGrad(double log_pi_mean) {
  const double alpha = this->alpha();
  const double slack = -log_pi_mean - options_.target_entropy;
  log_alpha_.grad(0, 0) = static_cast<Scalar>(alpha * slack);  // d(alpha * slack)/d(log alpha)
  return alpha * slack;
}

nn::Mat SacAgent::ReconstructionTarget(const nn::Mat& frames) const {
  const int k = spec_.observation.frames, hw = static_cast<int>(spec_.observation.Pixels());
  const Scalar bins = static_cast<Scalar>(1 << options_.reconstruction_bits);
  const Scalar drop = static_cast<Scalar>(1 << (8 - options_.reconstruction_bits));
  nn::Mat target(frames.rows(), frames.cols());
  for (Eigen::Index n = 0; n < frames.rows(); ++n) {
    for (int c = 0; c < k; ++c) {
      for (int p = 0; p < hw; ++p) {
        const Scalar byte = std::round(frames(n, c * hw + p) * Scalar(255.0));
        target(n, p * k + c) = std::floor(byte / drop) / bins - Scalar(0.5);
      }
    }
  }
  return target;
}

double SacAgent::ReconstructionTerm(const SharedEncoding& enc, const Batch& b, nn::Mat* d_latent) {
  DecoderActivations dec;
  const nn::Mat& z = enc.head.latent;
  decoder_.Forward(z, &dec);
  const nn::Mat err = dec.reconstruction() - ReconstructionTarget(b.frames);
  const double n = b.size(), elems = static_cast<double>(err.size());
  const double lambda = options_.decoder_latent_lambda;
  decoder_.Backward(z, dec, static_cast<Scalar>(2.0 / elems) * err, d_latent);
  *d_latent += static_cast<Scalar>(lambda / n) * z;
  return err.cast<double>().squaredNorm() / elems + lambda * 0.5 * z.cast<double>().squaredNorm() / n;
}

double SacAgent::ReconstructionLossAndGrad(const SharedEncoding& enc, const Batch& b) {
  nn::ZeroGrad(encoder_adam_.parameters());
  nn::ZeroGrad(decoder_adam_.parameters());
  nn::Mat d_latent;
  const double loss = ReconstructionTerm(enc, b, &d_latent);
  BackwardEncoder(enc, b, d_latent);
  return loss;
}

void SacAgent::ActorAndTemperatureStep(const SharedEncoding& enc, const Batch& b, UpdateMetrics* m) {
  if (updates_ % options_.actor_update_every != 0) return;
  double log_pi_mean = 0;
  // The hard-concrete gates' noise comes from a generator of its own, seeded from the agent's:
  // the other gates draw nothing, and their runs stay as they were.
  std::optional<std::mt19937_64> gate_rng;
  if (spec_.cfs.enabled && spec_.cfs.gate == policy::CfsGate::kHardConcrete) gate_rng.emplace(rng_());
  m->actor_loss = ActorLossAndGrad(enc, b, DrawNoise(b.size()), &log_pi_mean, &last_masks_, &last_actor_,
                                   gate_rng ? &*gate_rng : nullptr);
  actor_adam_.Step();
  m->alpha_loss = TemperatureLossAndGrad(log_pi_mean);
  alpha_adam_.Step();
  m->entropy = -log_pi_mean;
  m->actor_updated = true;
}

void SacAgent::TargetStep() {
  if (updates_ % options_.target_update_every != 0) return;
  nn::SoftUpdate(critic_.QParameters(), target_critic_.QParameters(), options_.critic_tau);
  nn::SoftUpdate(trunk_.Parameters(), target_trunk_.Parameters(), options_.encoder_tau);
  nn::SoftUpdate(critic_.head().Parameters(), target_critic_.head().Parameters(), options_.encoder_tau);
}

UpdateMetrics SacAgent::Update(const Batch& b) {
  UpdateMetrics m;
  m.update = updates_;
  m.lr_scale = LearningRateScale(options_, updates_);
  const auto scaled = [&](float lr) { return static_cast<float>(lr * m.lr_scale); };
  critic_adam_.set_lr(scaled(options_.critic_lr));
  actor_adam_.set_lr(scaled(options_.actor_lr));
  encoder_adam_.set_lr(scaled(options_.encoder_lr));
  decoder_adam_.set_lr(scaled(options_.decoder_lr));
  actor_.SetUpdate(updates_);  // the CFS eps schedule
  const nn::Mat target_q = TargetQ(b, DrawNoise(b.size()));
  m.target_q_mean = target_q.cast<double>().mean();
  SharedEncoding enc;
  if (options_.fused_encoder_update) {
    Encode(b.frames, &enc);
    std::tie(m.critic_loss, m.reconstruction_loss) = CriticAndReconstructionLossAndGrad(enc, b, target_q, &m.q_mean);
    m.critic_grad_norm = ClipCriticGradient();
    critic_adam_.Step();
    decoder_adam_.Step();
    ActorAndTemperatureStep(enc, b, &m);
    TargetStep();
  } else {
    m.critic_loss = CriticLossAndGrad(b, target_q, &m.q_mean);
    m.critic_grad_norm = ClipCriticGradient();
    critic_adam_.Step();
    Encode(b.frames, &enc);
    ActorAndTemperatureStep(enc, b, &m);
    TargetStep();
    m.reconstruction_loss = ReconstructionLossAndGrad(enc, b);
    encoder_adam_.Step();
    decoder_adam_.Step();
  }
  // The policy as this update leaves it (the RAE step moves the trunk after the actor's).
  if (m.actor_updated && !averaged_policy_.empty()) {
    nn::SoftUpdate(PolicyParameters(), averaged_policy_, options_.policy_average_tau);
  }
  m.alpha = alpha();
  m.cfs_masks = last_masks_;
  m.cfs_eps = spec_.cfs.enabled ? policy::CfsEpsAt(spec_.cfs, updates_) : 0.0;
  m.actor = last_actor_;
  ++updates_;
  return m;
}

nn::ParameterList SacAgent::AllParameters() {
  nn::ParameterList all = Concat(trunk_.Parameters(), target_trunk_.Parameters());
  for (const auto& list :
       {critic_.Parameters(), target_critic_.Parameters(), actor_.Parameters(), decoder_.Parameters()}) {
    all = Concat(all, list);
  }
  all.push_back(&log_alpha_);
  return all;
}

std::vector<std::pair<const char*, nn::Adam*>> SacAgent::Optimizers() {
  return {{"critic", &critic_adam_},
          {"actor", &actor_adam_},
          {"alpha", &alpha_adam_},
          {"encoder", &encoder_adam_},
          {"decoder", &decoder_adam_}};
}

namespace {

void PutTensor(const std::string& name, const nn::Mat& m, checkpoint::Tensor* t) {
  t->set_name(name);
  t->set_rows(static_cast<int>(m.rows()));
  t->set_cols(static_cast<int>(m.cols()));
  const Eigen::Matrix<float, Eigen::Dynamic, 1> values =
      Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(m.data(), m.size()).cast<float>();
  t->mutable_values()->Assign(values.data(), values.data() + values.size());
}

Status CheckTensor(const checkpoint::Tensor& t, const std::string& name, const nn::Mat& m, const std::string& where) {
  if (t.name() == name && t.rows() == m.rows() && t.cols() == m.cols() && t.values_size() == m.size()) {
    return Status::Ok();
  }
  return InvalidArgument(where + ": checkpoint has \"" + t.name() + "\" [" + std::to_string(t.rows()) + " x " +
                         std::to_string(t.cols()) + "], this network \"" + name + "\" [" + std::to_string(m.rows()) +
                         " x " + std::to_string(m.cols()) + "] (a different architecture: check the network config)");
}

void GetTensor(const checkpoint::Tensor& t, nn::Mat* m) {
  Eigen::Map<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(m->data(), m->size()) =
      Eigen::Map<const Eigen::VectorXf>(t.values().data(), t.values_size()).cast<Scalar>();
}

}  // namespace

void SacAgent::SaveState(checkpoint::Payload* out) {
  out->set_updates(updates_);
  out->set_architecture_fingerprint(nn::Fingerprint(PolicyParameters()));
  const std::vector<float> policy = EvaluatedPolicy();
  out->mutable_policy()->Assign(policy.begin(), policy.end());
  out->clear_parameters();
  for (const nn::Parameter* p : AllParameters()) PutTensor(p->name, p->value, out->add_parameters());
  out->clear_optimizers();
  for (auto& [name, adam] : Optimizers()) {
    auto* o = out->add_optimizers();
    o->set_name(name);
    o->set_steps(adam->steps());
    for (std::size_t i = 0; i < adam->parameters().size(); ++i) {
      PutTensor(adam->parameters()[i]->name, adam->first_moments()[i], o->add_first_moments());
      PutTensor(adam->parameters()[i]->name, adam->second_moments()[i], o->add_second_moments());
    }
  }
  std::ostringstream rng;
  rng << rng_;
  out->set_rng_state(rng.str());
}

Status SacAgent::LoadState(const checkpoint::Payload& in) {
  const nn::ParameterList params = AllParameters();
  const auto optimizers = Optimizers();
  if (in.parameters_size() != static_cast<int>(params.size()) ||
      in.optimizers_size() != static_cast<int>(optimizers.size())) {
    return InvalidArgument("checkpoint holds " + std::to_string(in.parameters_size()) + " tensors and " +
                           std::to_string(in.optimizers_size()) + " optimisers, this learner " +
                           std::to_string(params.size()) + " and " + std::to_string(optimizers.size()) +
                           " (a different architecture: check the network config)");
  }
  for (std::size_t i = 0; i < params.size(); ++i) {
    CFSNAV_RETURN_IF_ERROR(
        CheckTensor(in.parameters(static_cast<int>(i)), params[i]->name, params[i]->value, "parameters"));
  }
  for (std::size_t k = 0; k < optimizers.size(); ++k) {
    const auto& o = in.optimizers(static_cast<int>(k));
    nn::Adam* adam = optimizers[k].second;
    const std::string where = std::string("optimiser ") + optimizers[k].first;
    if (o.name() != optimizers[k].first || o.first_moments_size() != static_cast<int>(adam->parameters().size()) ||
        o.second_moments_size() != o.first_moments_size()) {
      return InvalidArgument(where + ": checkpoint has \"" + o.name() + "\" with " +
                             std::to_string(o.first_moments_size()) + " moments, this learner needs " +
                             std::to_string(adam->parameters().size()));
    }
    for (std::size_t i = 0; i < adam->parameters().size(); ++i) {
      const nn::Parameter* p = adam->parameters()[i];
      CFSNAV_RETURN_IF_ERROR(CheckTensor(o.first_moments(static_cast<int>(i)), p->name, p->value, where));
      CFSNAV_RETURN_IF_ERROR(CheckTensor(o.second_moments(static_cast<int>(i)), p->name, p->value, where));
    }
  }
  if (!averaged_policy_.empty() && in.policy_size() != static_cast<int>(averaged_policy_.size())) {
    return InvalidArgument("checkpoint policy: " + std::to_string(in.policy_size()) +
                           " floats, the averaged policy (sac.policy_average_tau) needs " +
                           std::to_string(averaged_policy_.size()));
  }
  std::mt19937_64 rng;
  std::istringstream rng_text(in.rng_state());
  rng_text >> rng;
  if (rng_text.fail()) return InvalidArgument("checkpoint rng_state: not a generator state");
  // Everything checked: now change the agent.
  for (std::size_t i = 0; i < params.size(); ++i) GetTensor(in.parameters(static_cast<int>(i)), &params[i]->value);
  for (std::size_t k = 0; k < optimizers.size(); ++k) {
    const auto& o = in.optimizers(static_cast<int>(k));
    nn::Adam* adam = optimizers[k].second;
    adam->set_steps(o.steps());
    for (std::size_t i = 0; i < adam->parameters().size(); ++i) {
      GetTensor(o.first_moments(static_cast<int>(i)), &adam->first_moments()[i]);
      GetTensor(o.second_moments(static_cast<int>(i)), &adam->second_moments()[i]);
    }
  }
  if (!averaged_policy_.empty()) averaged_policy_.assign(in.policy().begin(), in.policy().end());
  rng_ = rng;
  updates_ = in.updates();
  return Status::Ok();
}

std::vector<float> SacAgent::EvaluatedPolicy() {
  if (!averaged_policy_.empty()) return averaged_policy_;
  std::vector<float> trained;
  nn::FlattenValues(PolicyParameters(), &trained);
  return trained;
}

}  // namespace cfsnav::learner::sac
