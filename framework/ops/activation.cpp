#include "framework/ops/activation.h"

#include <cmath>

#include "framework/autograd/node.h"
#include "framework/ops/arith.h"
#include "framework/ops/kernels.h"

namespace hf {

namespace {

// A constant tensor of x's dtype: 1 where pred(x) holds, 0 elsewhere (no autograd, so no second derivative).
template <typename P>
Tensor mask_where(const Tensor& x, const char* op, P pred) {
  return dispatch_float(x.dtype(), op, [&]<typename T>() {
    return kernels::map1<T>(x, [pred](T v) { return pred(static_cast<double>(v)) ? T(1) : T(0); });
  });
}

// out = f(x) elementwise for a floating x (f takes and returns the element type).
template <typename F>
Tensor unary(const char* op, const Tensor& x, F f) {
  HF_CHECK(x.defined(), op, ": undefined input");
  return dispatch_float(x.dtype(), op, [&]<typename T>() { return kernels::map1<T>(x, [f](T v) { return f(v); }); });
}

}  // namespace

Tensor relu(const Tensor& x) {
  Tensor y = unary("relu", x, [](auto v) { return v > 0 ? v : decltype(v)(0); });
  return record("relu", {x}, y, {x}, [](const BackwardContext& c) {
    return Tensors{c.grad() * mask_where(c.saved(0), "relu", [](double v) { return v > 0; })};
  });
}

Tensor leaky_relu(const Tensor& x, double negative_slope) {
  Tensor y = unary("leaky_relu", x, [negative_slope](auto v) {
    using T = decltype(v);
    return v > 0 ? v : static_cast<T>(negative_slope) * v;
  });
  return record("leaky_relu", {x}, y, {x}, [negative_slope](const BackwardContext& c) {
    // slope: 1 on the positive side, negative_slope elsewhere, as a constant.
    Tensor pos = mask_where(c.saved(0), "leaky_relu", [](double v) { return v > 0; });
    Tensor slope = add(mul(pos, 1.0 - negative_slope), negative_slope);
    return Tensors{c.grad() * slope};
  });
}

Tensor elu(const Tensor& x, double alpha) {
  Tensor y = unary("elu", x, [alpha](auto v) {
    using T = decltype(v);
    return v > 0 ? v : static_cast<T>(alpha * std::expm1(static_cast<double>(v)));
  });
  return record("elu", {x}, y, {x, y}, [alpha](const BackwardContext& c) {
    // d/dx = 1 for x > 0, alpha * exp(x) = y + alpha otherwise (y keeps the second derivative).
    Tensor pos = mask_where(c.saved(0), "elu", [](double v) { return v > 0; });
    Tensor neg_side = rsub(1.0, pos);
    return Tensors{c.grad() * (pos + neg_side * add(c.saved(1), alpha))};
  });
}

Tensor tanh(const Tensor& x) {
  Tensor y = unary("tanh", x, [](auto v) { return std::tanh(v); });
  return record("tanh", {x}, y, {y}, [](const BackwardContext& c) {
    Tensor yv = c.saved(0);
    return Tensors{c.grad() * rsub(1.0, yv * yv)};
  });
}

Tensor sigmoid(const Tensor& x) {
  Tensor y = unary("sigmoid", x, [](auto v) {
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
  Tensor y = unary("softplus", x, [beta, threshold](auto v) {
    using T = decltype(v);
    const double bx = beta * static_cast<double>(v);
    if (bx > threshold) return v;
    // log(1 + e^bx) = max(bx, 0) + log1p(e^-|bx|): no overflow for large |bx|.
    return static_cast<T>((std::max(bx, 0.0) + std::log1p(std::exp(-std::abs(bx)))) / beta);
  });
  return record("softplus", {x}, y, {x}, [beta, threshold](const BackwardContext& c) {
    Tensor xv = c.saved(0);
    Tensor lin = mask_where(xv, "softplus", [beta, threshold](double v) { return beta * v > threshold; });
    // d/dx = sigmoid(beta x) on the smooth side, 1 on the linear side.
    return Tensors{c.grad() * (lin + rsub(1.0, lin) * sigmoid(mul(xv, beta)))};
  });
}

}  // namespace hf
