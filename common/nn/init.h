// The initialisers of SAC-AE: orthogonal linear weights (zero bias) and delta-orthogonal 3x3
// kernels (only the centre tap non-zero, orthogonal, with the ReLU gain sqrt(2)). Every draw
// takes an explicit generator. Pure functions; thread-safe on distinct generators.
#pragma once

#include <random>

#include "common/nn/parameter.h"

namespace cfsnav::nn {

// rows x cols with orthonormal rows or columns (whichever is fewer), scaled by gain.
Mat Orthogonal(int rows, int cols, Scalar gain, std::mt19937_64* rng);

void InitOrthogonal(Parameter* weight, Parameter* bias, std::mt19937_64* rng, Scalar gain = Scalar(1.0));
// weight is [9*C_in, C_out]: the centre tap (k = 4) gets Orthogonal(C_in, C_out, gain).
void InitDeltaOrthogonal(Parameter* weight, Parameter* bias, int in_channels, std::mt19937_64* rng);

}  // namespace cfsnav::nn
