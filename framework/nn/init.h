// In-place parameter initialisers (torch.nn.init), drawing from an explicit Generator so runs are
// reproducible. They write under no-grad, so they work on parameters that require grad.
#pragma once
#include <cstdint>
#include <utility>

#include "framework/core/rng.h"
#include "framework/core/tensor.h"

namespace hf::init {

enum class FanMode { fan_in, fan_out };

// torch's rule: fan_in = size(1) * receptive field, fan_out = size(0) * receptive field, where the
// receptive field is the product of dims 2.. (a conv kernel's spatial size). Needs dim >= 2.
std::pair<int64_t, int64_t> fan_in_and_fan_out(const Tensor& t);
// sqrt(2 / (1 + a^2)): the gain of leaky_relu with negative slope a (a = 0: relu).
double leaky_relu_gain(double a);

Tensor& uniform_(Tensor& t, Generator& gen, double lo = 0.0, double hi = 1.0);
Tensor& normal_(Tensor& t, Generator& gen, double mean = 0.0, double std = 1.0);
Tensor& constant_(Tensor& t, double value);
Tensor& zeros_(Tensor& t);
Tensor& ones_(Tensor& t);
// U(-a, a) with a = gain * sqrt(6 / (fan_in + fan_out)).
Tensor& xavier_uniform_(Tensor& t, Generator& gen, double gain = 1.0);
// N(0, std^2) with std = gain * sqrt(2 / (fan_in + fan_out)).
Tensor& xavier_normal_(Tensor& t, Generator& gen, double gain = 1.0);
// U(-b, b) with b = leaky_relu_gain(a) * sqrt(3 / fan) (torch's default nonlinearity, leaky_relu).
Tensor& kaiming_uniform_(Tensor& t, Generator& gen, double a = 0.0, FanMode mode = FanMode::fan_in);
// N(0, std^2) with std = leaky_relu_gain(a) / sqrt(fan).
Tensor& kaiming_normal_(Tensor& t, Generator& gen, double a = 0.0, FanMode mode = FanMode::fan_in);

// U(-1/sqrt(fan_in), 1/sqrt(fan_in)): torch's default bias of Linear and the conv layers.
Tensor& fan_in_uniform_(Tensor& t, Generator& gen, int64_t fan_in);

}  // namespace hf::init
