#include "framework/ops/activation.h"

#include <cmath>

#include "framework/autograd/node.h"
#include "framework/ops/arith.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/kernels.h"
#include "framework/ops/shape.h"
#include "framework/core/error.h"

namespace hf {

Tensor relu(const Tensor& x) {
  Tensor y = kernels::unary("relu", x, [](auto v) { return v > 0 ? v : decltype(v)(0); });
  // where, not a 0/1 product, so an infinite incoming gradient on the flat side gives 0, not NaN.
  return record("relu", {x}, y, {x}, [](const BackwardContext& c) {
    return Tensors{where(gt(c.saved(0), 0.0), c.grad(), 0.0)};
  });
}

Tensor leaky_relu(const Tensor& x, double negative_slope) {
  Tensor y = kernels::unary("leaky_relu", x, [negative_slope](auto v) {
    using T = decltype(v);
    return v > 0 ? v : static_cast<T>(negative_slope) * v;
  });
  return record("leaky_relu", {x}, y, {x}, [negative_slope](const BackwardContext& c) {
    return Tensors{where(gt(c.saved(0), 0.0), c.grad(), mul(c.grad(), negative_slope))};
  });
}

// Written with where and a broadcast product, so both gradients (x and the slopes) and their derivatives are the
// engine's own.
Tensor prelu(const Tensor& x, const Tensor& weight) {
  HF_CHECK(x.defined() && x.dim() >= 2 && weight.defined() && weight.dim() == 1 &&
               (weight.size(0) == 1 || weight.size(0) == x.size(1)),
           "prelu: weight ", weight.describe(), " should be [1] or [C] for input ", x.describe());
  Shape s(static_cast<size_t>(x.dim()), 1);
  s[1] = weight.size(0);
  return where(gt(x, 0.0), x, mul(x, reshape(weight, s)));
}

Tensor elu(const Tensor& x, double alpha) {
  Tensor y = kernels::unary("elu", x, [alpha](auto v) {
    using T = decltype(v);
    return v > 0 ? v : static_cast<T>(alpha * std::expm1(static_cast<double>(v)));
  });
  return record("elu", {x}, y, {x, y}, [alpha](const BackwardContext& c) {
    // d/dx = 1 for x > 0, alpha * exp(x) = y + alpha otherwise (y keeps the second derivative).
    return Tensors{where(gt(c.saved(0), 0.0), c.grad(), c.grad() * add(c.saved(1), alpha))};
  });
}

Tensor tanh(const Tensor& x) {
  Tensor y = kernels::unary("tanh", x, [](auto v) { return std::tanh(v); });
  return record("tanh", {x}, y, {y}, [](const BackwardContext& c) {
    Tensor yv = c.saved(0);
    return Tensors{c.grad() * rsub(1.0, yv * yv)};
  });
}

Tensor sigmoid(const Tensor& x) {
  Tensor y = kernels::unary("sigmoid", x, [](auto v) {
    using T = decltype(v);
    // Split by sign so exp never overflows.
    if (v >= 0) return T(1) / (T(1) + std::exp(-v));
    T e = std::exp(v);
    return e / (T(1) + e);
  });
  return record("sigmoid", {x}, y, {y}, [](const BackwardContext& c) {
    Tensor yv = c.saved(0);
    return Tensors{c.grad() * yv * rsub(1.0, yv)};
  });
}

Tensor softplus(const Tensor& x, double beta, double threshold) {
  HF_CHECK(beta != 0.0, "softplus: beta must be nonzero");
  Tensor y = kernels::unary("softplus", x, [beta, threshold](auto v) {
    using T = decltype(v);
    const double bx = beta * static_cast<double>(v);
    if (bx > threshold) return v;
    // log(1 + e^bx) = max(bx, 0) + log1p(e^-|bx|): no overflow for large |bx|.
    return static_cast<T>((std::max(bx, 0.0) + std::log1p(std::exp(-std::abs(bx)))) / beta);
  });
  return record("softplus", {x}, y, {x}, [beta, threshold](const BackwardContext& c) {
    Tensor xv = c.saved(0);
    // d/dx = 1 on the linear side, sigmoid(beta x) on the smooth side.
    Tensor linear = gt(mul(xv.detach(), beta), threshold);
    return Tensors{where(linear, c.grad(), c.grad() * sigmoid(mul(xv, beta)))};
  });
}

}  // namespace hf
