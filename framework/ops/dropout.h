// Dropout: zeroes each element with probability p while training and rescales the rest by 1 / (1 - p).
#pragma once
#include "framework/core/rng.h"
#include "framework/core/tensor.h"

namespace hf {

// x itself when !training or p == 0. Otherwise the keep mask (Bernoulli(1 - p)) is drawn from `gen`
// element by element in row-major order, so a seeded generator reproduces it. p must be in [0, 1).
Tensor dropout(const Tensor& x, double p, bool training, Generator& gen);

}  // namespace hf
