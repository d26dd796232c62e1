// A trainable tensor and its gradient, and the flat (de)serialisation of a list of them with an
// architecture fingerprint: a hash of every parameter's name and shape, so that weights saved
// from one architecture are refused, with a clear error, by another.
// Parameters are owned by their layers; lists hold non-owning pointers. Not thread-safe.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/nn/tensor.h"
#include "common/util/status.h"

namespace cfsnav::nn {

struct Parameter {
  Parameter(std::string name_, int rows, int cols)
      : name(std::move(name_)), value(Mat::Zero(rows, cols)), grad(Mat::Zero(rows, cols)) {}
  std::string name;
  Mat value;
  Mat grad;  // accumulated by Backward(); cleared by ZeroGrad()
};

using ParameterList = std::vector<Parameter*>;

// Appends `more` to *list; Concat returns a + b. How modules build their parameter lists.
void Append(const ParameterList& more, ParameterList* list);
ParameterList Concat(ParameterList a, const ParameterList& b);

void ZeroGrad(const ParameterList& params);
// The L2 norm of all the gradients together (double accumulation), and grad *= factor for each.
double GradNorm(const ParameterList& params);
void ScaleGrads(const ParameterList& params, Scalar factor);
int64_t ParameterCount(const ParameterList& params);

// FNV-1a over names and shapes, in order.
uint64_t Fingerprint(const ParameterList& params);

// All values, in order, into one vector of ParameterCount() floats.
void FlattenValues(const ParameterList& params, std::vector<float>* out);

// The inverse of FlattenValues(). Refuses (and changes nothing) when the fingerprint or the
// size differs; the error names both fingerprints or sizes.
Status LoadFlatValues(const ParameterList& params, std::span<const float> flat, uint64_t fingerprint);

// target = (1 - tau) * target + tau * source, parameter by parameter (same architecture).
void SoftUpdate(const ParameterList& source, const ParameterList& target, Scalar tau);
// The same into a flat copy (FlattenValues' order and size) of `source`'s architecture.
void SoftUpdate(const ParameterList& source, std::span<float> target, Scalar tau);
void CopyValues(const ParameterList& source, const ParameterList& target);

}  // namespace cfsnav::nn
