// StyleGAN2's modulated convolution (paper §3.2; Karras et al. 2020 §2.2; stylegan2-ada-pytorch
// training/networks.py modulated_conv2d, the non-fused training path): x * s -> conv -> * demodulation + noise.
#pragma once
#include <cstdint>

#include "framework/core/tensor.h"

namespace hf::stylegan2 {

// The demodulation coefficients rsqrt(sum_{i,k} (w[o,i,k] s[n,i])^2 + 1e-8), [N, O], computed as
// (s^2) (sum_k w^2)^T so the [N, O, I, k, k] modulated weight is never formed.
Tensor demodulation_coefficients(const Tensor& weight, const Tensor& styles);

// x [N, I, H, W], weight [O, I, k, k], styles [N, I]; noise broadcastable to the output or undefined.
// demodulate: the output of every (n, o) is scaled to unit expected variance for unit-variance input.
Tensor modulated_conv2d(const Tensor& x, const Tensor& weight, const Tensor& styles, const Tensor& noise,
                        bool demodulate, const Tensor& filter = Tensor(), int64_t up = 1, int64_t padding = 0);

}  // namespace hf::stylegan2
