// StyleGAN2's bias + activation with gain and clamp (paper §3.2, following stylegan2-ada-pytorch's
// torch_utils/ops/bias_act.py, reference path) and normalize_2nd_moment (training/networks.py; spec §3.2-3.3).
#pragma once
#include <optional>

#include "framework/core/tensor.h"

namespace hf::stylegan2 {

// The activations the networks use: linear (gain 1) and lrelu (slope 0.2, gain sqrt(2)).
enum class Activation { linear, lrelu };

// sqrt(2) for lrelu, 1 for linear: stylegan2-ada's def_gain.
double default_gain(Activation act);

// act(x + b) * default_gain(act) * gain, clamped to [-clamp, clamp] when clamp is given; b [C] is added along
// axis 1 (undefined: no bias).
Tensor bias_act(const Tensor& x, const Tensor& b, Activation act, double gain = 1.0,
                std::optional<double> clamp = std::nullopt);

// x * rsqrt(mean(x^2 over axis 1) + eps): z and the embedded label are normalised this way.
Tensor normalize_2nd_moment(const Tensor& x, double eps = 1e-8);

}  // namespace hf::stylegan2
