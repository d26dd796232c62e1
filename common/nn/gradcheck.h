// Finite-difference gradient checks, the test oracle of every layer and every loss: central
// differences of a scalar loss against an analytic gradient, on sampled entries.
// Tolerances are the caller's (stated in each test). Single-threaded.
#pragma once

#include <functional>
#include <random>
#include <string>

#include "common/nn/tensor.h"

namespace cfsnav::nn {

struct GradCheckResult {
  double max_rel_error = 0;  // |analytic - numeric| / max(|analytic|, |numeric|, abs_floor)
  int checked = 0;
  std::string worst;  // "entry i: analytic a, numeric n"
};

// Perturbs entries of *values by +-step, re-evaluating loss() (which must read *values), and
// compares with analytic (same shape). Checks every entry when there are at most max_entries,
// else max_entries drawn from rng. *values is restored.
GradCheckResult CheckGradient(Mat* values, const Mat& analytic, const std::function<double()>& loss, double step,
                              int max_entries, std::mt19937_64* rng, double abs_floor = 1e-2);

// The directional form, for whole losses through deep float32 networks: along a random unit
// direction v over `values`, compares analytic . v with (loss(x + h v) - loss(x - h v)) / 2h.
// Each entry moves only by about h / sqrt(n), so ReLU kinks are rarely crossed, and the signal
// is the whole gradient's norm rather than one small entry. *values is restored.
struct DirectionalCheck {
  double analytic = 0, numeric = 0;
  double rel_error() const;
};
DirectionalCheck CheckDirectionalGradient(Mat* values, const Mat& analytic, const std::function<double()>& loss,
                                          double step, std::mt19937_64* rng);

}  // namespace cfsnav::nn
