#include "common/nn/parameter.h"

#include <cassert>
#include <cmath>
#include <sstream>

namespace cfsnav::nn {
namespace {

void Fnv(uint64_t* h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    *h ^= p[i];
    *h *= 1099511628211ull;
  }
}

std::string Hex(uint64_t v) {
  std::ostringstream out;
  out << std::hex << v;
  return out.str();
}

}  // namespace

void Append(const ParameterList& more, ParameterList* list) { list->insert(list->end(), more.begin(), more.end()); }

ParameterList Concat(ParameterList a, const ParameterList& b) {
  Append(b, &a);
  return a;
}

void ZeroGrad(const ParameterList& params) {
  for (Parameter* p : params) p->grad.setZero();
}

double GradNorm(const ParameterList& params) {
  double sum = 0;
  for (const Parameter* p : params) sum += p->grad.cast<double>().squaredNorm();
  return std::sqrt(sum);
}

void ScaleGrads(const ParameterList& params, Scalar factor) {
  for (Parameter* p : params) p->grad *= factor;
}

int64_t ParameterCount(const ParameterList& params) {
  int64_t n = 0;
  for (const Parameter* p : params) n += p->value.size();
  return n;
}

uint64_t Fingerprint(const ParameterList& params) {
  uint64_t h = 14695981039346656037ull;
  for (const Parameter* p : params) {
    Fnv(&h, p->name.data(), p->name.size());
    const int64_t shape[2] = {p->value.rows(), p->value.cols()};
    Fnv(&h, shape, sizeof(shape));
  }
  return h;
}

void FlattenValues(const ParameterList& params, std::vector<float>* out) {
  out->resize(static_cast<std::size_t>(ParameterCount(params)));
  float* dst = out->data();
  for (const Parameter* p : params) {
    Eigen::Map<Eigen::VectorXf>(dst, p->value.size()) =
        Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(p->value.data(), p->value.size()).cast<float>();
    dst += p->value.size();
  }
}

Status LoadFlatValues(const ParameterList& params, std::span<const float> flat, uint64_t fingerprint) {
  const uint64_t mine = Fingerprint(params);
  if (fingerprint != mine) {
    return InvalidArgument("architecture fingerprint " + Hex(fingerprint) + " does not match this network's " +
                           Hex(mine) + " (different layer shapes: check the network config)");
  }
  const auto expected = static_cast<std::size_t>(ParameterCount(params));
  if (flat.size() != expected) {
    return InvalidArgument("parameter data has " + std::to_string(flat.size()) + " floats, the network needs " +
                           std::to_string(expected));
  }
  const float* src = flat.data();
  for (Parameter* p : params) {
    Eigen::Map<Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(p->value.data(), p->value.size()) =
        Eigen::Map<const Eigen::VectorXf>(src, p->value.size()).cast<Scalar>();
    src += p->value.size();
  }
  return Status::Ok();
}

void SoftUpdate(const ParameterList& source, const ParameterList& target, Scalar tau) {
  assert(source.size() == target.size());
  for (std::size_t i = 0; i < source.size(); ++i) {
    target[i]->value = (Scalar(1.0) - tau) * target[i]->value + tau * source[i]->value;
  }
}

void SoftUpdate(const ParameterList& source, std::span<float> target, Scalar tau) {
  assert(target.size() == static_cast<std::size_t>(ParameterCount(source)));
  float* dst = target.data();
  for (const Parameter* p : source) {
    auto avg = Eigen::Map<Eigen::VectorXf>(dst, p->value.size());
    const auto src = Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>>(p->value.data(), p->value.size());
    avg = ((Scalar(1.0) - tau) * avg.cast<Scalar>() + tau * src).cast<float>();
    dst += p->value.size();
  }
}

void CopyValues(const ParameterList& source, const ParameterList& target) {
  assert(source.size() == target.size());
  for (std::size_t i = 0; i < source.size(); ++i) target[i]->value = source[i]->value;
}

}  // namespace cfsnav::nn
