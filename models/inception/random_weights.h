// Deterministic random weights for the FID Inception, reproducible bit for bit outside C++ (the parity fixture's
// script, scripts/make_inception_fixtures.py, computes the same values with numpy): element i (from 0, row-major)
// of the tensor named n gets u = (splitmix64(fnv1a64(n) ^ (seed * 0x9E3779B97F4A7C15) + (i + 1) *
// 0x9E3779B97F4A7C15) >> 11) * 2^-53 in [0, 1), computed in float64 and rounded once to the tensor's dtype:
//   *.conv.weight [o, i, kh, kw]   (2u - 1) * sqrt(6 / (i kh kw))   (He-uniform, so activations keep their scale)
//   *.bn.weight, *.bn.running_var  0.5 + u
//   *.bn.bias, *.bn.running_mean   (2u - 1) * 0.1
//   fc.weight, fc.bias             (2u - 1) / sqrt(2048)
//   *.num_batches_tracked          0
// Such a network is a fixed random feature extractor: its FID is not comparable to published FID.
#pragma once
#include <cstdint>
#include <string>

#include "framework/nn/module.h"

namespace hf::inception {

uint64_t fnv1a64(const std::string& s);
uint64_t splitmix64(uint64_t x);  // the finaliser (Steele et al.'s mix of state x)

// Fills every parameter and buffer of `m` by the rules above; a tensor that matches no rule is an error naming it.
void fill_random_weights(Module& m, uint64_t seed);

}  // namespace hf::inception
