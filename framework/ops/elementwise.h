// Elementwise math: pow, exp/log/sqrt/rsqrt/abs/square/sign, clamp, where, comparisons (uint8 masks),
// maximum/minimum. Binary forms broadcast; their gradients are summed back with sum_to.
#pragma once
#include <optional>

#include "framework/core/tensor.h"

namespace hf {

Tensor pow(const Tensor& x, double exponent);
Tensor pow(const Tensor& x, const Tensor& exponent);  // broadcasting; d/de = x^e * log x (0 where x == 0)
Tensor exp(const Tensor& x);
Tensor log(const Tensor& x);
Tensor sqrt(const Tensor& x);
Tensor rsqrt(const Tensor& x);  // 1 / sqrt(x)
Tensor abs(const Tensor& x);
Tensor square(const Tensor& x);
Tensor sign(const Tensor& x);  // -1, 0 or 1; a constant (not differentiable)
// min(max(x, lo), hi) with either bound optional; the gradient passes where lo < x < hi.
Tensor clamp(const Tensor& x, std::optional<double> lo, std::optional<double> hi);

// mask ? a : b elementwise; the mask may have any dtype (nonzero = true); all three broadcast. Differentiable
// in a and b, not in the mask.
Tensor where(const Tensor& mask, const Tensor& a, const Tensor& b);
Tensor where(const Tensor& mask, const Tensor& a, double b);
Tensor where(const Tensor& mask, double a, const Tensor& b);

// Comparisons: uint8 masks (1 = true) of the broadcast shape; any dtype, both operands the same; constants.
Tensor gt(const Tensor& a, const Tensor& b);
Tensor lt(const Tensor& a, const Tensor& b);
Tensor ge(const Tensor& a, const Tensor& b);
Tensor le(const Tensor& a, const Tensor& b);
Tensor eq(const Tensor& a, const Tensor& b);
Tensor gt(const Tensor& a, double b);
Tensor lt(const Tensor& a, double b);
Tensor ge(const Tensor& a, double b);
Tensor le(const Tensor& a, double b);
Tensor eq(const Tensor& a, double b);

// Elementwise max / min of two broadcast tensors (NaN propagates); on ties the gradient goes to a.
Tensor maximum(const Tensor& a, const Tensor& b);
Tensor minimum(const Tensor& a, const Tensor& b);

}  // namespace hf
