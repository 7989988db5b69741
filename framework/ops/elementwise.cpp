#include "framework/ops/elementwise.h"

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "framework/autograd/node.h"
#include "framework/core/iter.h"
#include "framework/ops/arith.h"
#include "framework/ops/broadcast.h"
#include "framework/ops/kernels.h"

namespace hf {

namespace {

template <typename F>
Tensor binary(const char* op, const Tensor& a, const Tensor& b, const Shape& shape, F f) {
  return dispatch_float(a.dtype(), op, [&]<typename T>() {
    return kernels::map2<T>(a, b, shape, [f](T x, T y) { return f(x, y); });
  });
}

// A constant of x's dtype: 1 where pred(x) holds, 0 elsewhere (no autograd, so no second derivative).
template <typename P>
Tensor mask_of(const Tensor& x, const char* op, P pred) {
  return dispatch_float(x.dtype(), op, [&]<typename T>() {
    return kernels::map1<T>(x, [pred](T v) { return pred(static_cast<double>(v)) ? T(1) : T(0); });
  });
}

// uint8 result of pred(a[i], b[i]) over the broadcast shape, for any (same) dtype of a and b.
template <typename P>
Tensor compare(const char* op, const Tensor& a, const Tensor& b, P pred) {
  Shape shape = kernels::binary_shape(op, a, b);
  Tensor out = Tensor::empty(shape, DType::u8);
  uint8_t* o = out.data<uint8_t>();
  dispatch_all(a.dtype(), [&]<typename T>() {
    const T* pa = kernels::base_ptr<T>(a);
    const T* pb = kernels::base_ptr<T>(b);
    Shape sa = broadcast_strides(a.shape(), a.strides(), shape);
    Shape sb = broadcast_strides(b.shape(), b.strides(), shape);
    for_each_run<3>(shape, {out.strides(), sa, sb}, [&](const Offsets<3>& off, int64_t n, const Offsets<3>& s) {
      for (int64_t i = 0; i < n; ++i)
        o[off[0] + i] = pred(pa[off[1] + i * s[1]], pb[off[2] + i * s[2]]) ? uint8_t(1) : uint8_t(0);
    });
  });
  return out;
}

// uint8 result of pred(x[i], s). A floating x compares against s rounded to its dtype (as torch does, so
// a float32 filled with 0.1 equals 0.1); an integer x compares in double (so 2 != 2.5).
template <typename P>
Tensor compare_scalar(const char* op, const Tensor& x, double s, P pred) {
  HF_CHECK(x.defined(), op, ": undefined input");
  Tensor out = Tensor::empty(x.shape(), DType::u8);
  uint8_t* o = out.data<uint8_t>();
  dispatch_all(x.dtype(), [&]<typename T>() {
    using C = std::conditional_t<std::is_floating_point_v<T>, T, double>;
    const C v = static_cast<C>(s);
    const T* px = kernels::base_ptr<T>(x);
    for_each_run<2>(x.shape(), {out.strides(), x.strides()}, [&](const Offsets<2>& off, int64_t n, const Offsets<2>& st) {
      for (int64_t i = 0; i < n; ++i)
        o[off[0] + i] = pred(static_cast<C>(px[off[1] + i * st[1]]), v) ? uint8_t(1) : uint8_t(0);
    });
  });
  return out;
}

}  // namespace

// --- pow ------------------------------------------------------------------------------------------

Tensor pow(const Tensor& x, double exponent) {
  Tensor y = kernels::unary("pow", x, [exponent](auto v) {
    using T = decltype(v);
    return static_cast<T>(std::pow(static_cast<double>(v), exponent));
  });
  return record("pow_scalar", {x}, y, {x}, [exponent](const BackwardContext& c) {
    // d/dx x^e = e * x^(e-1); e == 0 is a constant (and x^-1 would be inf at 0).
    if (exponent == 0.0) return Tensors{mul(c.grad(), 0.0)};
    if (exponent == 1.0) return Tensors{c.grad()};
    return Tensors{c.grad() * mul(pow(c.saved(0), exponent - 1.0), exponent)};
  });
}

Tensor pow(const Tensor& x, const Tensor& exponent) {
  Shape shape = kernels::binary_shape("pow", x, exponent);
  Tensor y = binary("pow", x, exponent, shape, [](auto a, auto e) { return std::pow(a, e); });
  Shape sx = x.shape(), se = exponent.shape();
  return record("pow", {x, exponent}, y, {x, exponent, y}, [sx, se](const BackwardContext& c) {
    Tensor xv = c.saved(0), ev = c.saved(1);
    Tensor gx, ge;
    // e * x^(e-1), taken as 0 where e == 0 (x^-1 would be inf at x == 0).
    if (c.needs_input_grad(0)) gx = sum_to(where(eq(ev, 0.0), 0.0, c.grad() * ev * pow(xv, add(ev, -1.0))), sx);
    if (c.needs_input_grad(1)) {
      // x^e * log x, taken as 0 where x == 0 (log of 1 there keeps the backward of the backward finite).
      Tensor at_zero = eq(xv, 0.0);
      Tensor log_x = log(where(at_zero, 1.0, xv));
      ge = sum_to(c.grad() * c.saved(2) * log_x, se);
    }
    return Tensors{gx, ge};
  });
}

// --- unary math -----------------------------------------------------------------------------------

Tensor exp(const Tensor& x) {
  Tensor y = kernels::unary("exp", x, [](auto v) { return std::exp(v); });
  return record("exp", {x}, y, {y}, [](const BackwardContext& c) { return Tensors{c.grad() * c.saved(0)}; });
}

Tensor log(const Tensor& x) {
  Tensor y = kernels::unary("log", x, [](auto v) { return std::log(v); });
  return record("log", {x}, y, {x}, [](const BackwardContext& c) { return Tensors{c.grad() / c.saved(0)}; });
}

Tensor sqrt(const Tensor& x) {
  Tensor y = kernels::unary("sqrt", x, [](auto v) { return std::sqrt(v); });
  // d sqrt(x) = 1 / (2 sqrt(x)), from the saved output.
  return record("sqrt", {x}, y, {y}, [](const BackwardContext& c) {
    return Tensors{mul(c.grad() / c.saved(0), 0.5)};
  });
}

Tensor rsqrt(const Tensor& x) {
  Tensor y = kernels::unary("rsqrt", x, [](auto v) {
    using T = decltype(v);
    return T(1) / std::sqrt(v);
  });
  // d x^(-1/2) = -x^(-3/2) / 2 = -y^3 / 2.
  return record("rsqrt", {x}, y, {y}, [](const BackwardContext& c) {
    Tensor yv = c.saved(0);
    return Tensors{mul(c.grad() * yv * yv * yv, -0.5)};
  });
}

Tensor abs(const Tensor& x) {
  Tensor y = kernels::unary("abs", x, [](auto v) { return std::abs(v); });
  return record("abs", {x}, y, {x}, [](const BackwardContext& c) { return Tensors{c.grad() * sign(c.saved(0))}; });
}

Tensor square(const Tensor& x) {
  Tensor y = kernels::unary("square", x, [](auto v) { return v * v; });
  return record("square", {x}, y, {x}, [](const BackwardContext& c) {
    return Tensors{mul(c.grad() * c.saved(0), 2.0)};
  });
}

Tensor sign(const Tensor& x) {
  // Not recorded: the result is a constant, like a comparison.
  return kernels::unary("sign", x, [](auto v) {
    using T = decltype(v);
    return v > 0 ? T(1) : (v < 0 ? T(-1) : v);  // v itself keeps 0 and NaN
  });
}

Tensor clamp(const Tensor& x, std::optional<double> lo, std::optional<double> hi) {
  HF_CHECK(!lo || !hi || *lo <= *hi, "clamp: lower bound ", *lo, " is above upper bound ", *hi, " for ",
           x.describe());
  const double l = lo.value_or(-INFINITY), h = hi.value_or(INFINITY);
  Tensor y = kernels::unary("clamp", x, [l, h](auto v) {
    using T = decltype(v);
    const double d = static_cast<double>(v);
    return d < l ? static_cast<T>(l) : (d > h ? static_cast<T>(h) : v);  // NaN passes through
  });
  return record("clamp", {x}, y, {x}, [l, h](const BackwardContext& c) {
    return Tensors{where(mask_of(c.saved(0), "clamp", [l, h](double v) { return l < v && v < h; }), c.grad(), 0.0)};
  });
}

// --- where ----------------------------------------------------------------------------------------

Tensor where(const Tensor& mask, const Tensor& a, const Tensor& b) {
  HF_CHECK(mask.defined(), "where: undefined mask");
  Shape ab = kernels::binary_shape("where", a, b);
  HF_CHECK(is_floating(a.dtype()), "where: expected floating-point values, got ", a.describe(), " and ",
           b.describe());
  Shape shape = broadcast_shapes(mask.shape(), ab, "where");
  Tensor y = dispatch_all(mask.dtype(), [&]<typename Z>() {
    return dispatch_float(a.dtype(), "where", [&]<typename T>() {
      return kernels::map3<T, Z>(a, b, mask, shape, a.dtype(), [](T u, T v, Z m) { return m != Z(0) ? u : v; });
    });
  });
  Shape sa = a.shape(), sb = b.shape();
  return record("where", {a, b}, y, {mask}, [sa, sb](const BackwardContext& c) {
    Tensor m = c.saved(0);
    Tensor ga, gb;
    if (c.needs_input_grad(0)) ga = sum_to(where(m, c.grad(), 0.0), sa);
    if (c.needs_input_grad(1)) gb = sum_to(where(m, 0.0, c.grad()), sb);
    return Tensors{ga, gb};
  });
}

Tensor where(const Tensor& mask, const Tensor& a, double b) {
  HF_CHECK(a.defined(), "where: undefined operand");
  return where(mask, a, Tensor::scalar(b, a.dtype()));
}

Tensor where(const Tensor& mask, double a, const Tensor& b) {
  HF_CHECK(b.defined(), "where: undefined operand");
  return where(mask, Tensor::scalar(a, b.dtype()), b);
}

// --- comparisons ----------------------------------------------------------------------------------

Tensor gt(const Tensor& a, const Tensor& b) { return compare("gt", a, b, [](auto u, auto v) { return u > v; }); }
Tensor lt(const Tensor& a, const Tensor& b) { return compare("lt", a, b, [](auto u, auto v) { return u < v; }); }
Tensor ge(const Tensor& a, const Tensor& b) { return compare("ge", a, b, [](auto u, auto v) { return u >= v; }); }
Tensor le(const Tensor& a, const Tensor& b) { return compare("le", a, b, [](auto u, auto v) { return u <= v; }); }
Tensor eq(const Tensor& a, const Tensor& b) { return compare("eq", a, b, [](auto u, auto v) { return u == v; }); }
Tensor gt(const Tensor& a, double b) { return compare_scalar("gt", a, b, [](auto u, auto v) { return u > v; }); }
Tensor lt(const Tensor& a, double b) { return compare_scalar("lt", a, b, [](auto u, auto v) { return u < v; }); }
Tensor ge(const Tensor& a, double b) { return compare_scalar("ge", a, b, [](auto u, auto v) { return u >= v; }); }
Tensor le(const Tensor& a, double b) { return compare_scalar("le", a, b, [](auto u, auto v) { return u <= v; }); }
Tensor eq(const Tensor& a, double b) { return compare_scalar("eq", a, b, [](auto u, auto v) { return u == v; }); }

// --- maximum / minimum ----------------------------------------------------------------------------

namespace {

// pick_a(a, b) says where the result (and the gradient) comes from a; NaN in either operand propagates.
template <typename Pick>
Tensor extremum(const char* op, const Tensor& a, const Tensor& b, Pick pick_a) {
  Shape shape = kernels::binary_shape(op, a, b);
  Tensor y = binary(op, a, b, shape, [pick_a](auto u, auto v) { return (pick_a(u, v) || u != u) ? u : v; });
  Shape sa = a.shape(), sb = b.shape();
  return record(op, {a, b}, y, {a, b}, [op, sa, sb, pick_a](const BackwardContext& c) {
    Tensor from_a = compare(op, c.saved(0), c.saved(1), pick_a);
    Tensor ga, gb;
    if (c.needs_input_grad(0)) ga = sum_to(where(from_a, c.grad(), 0.0), sa);
    if (c.needs_input_grad(1)) gb = sum_to(where(from_a, 0.0, c.grad()), sb);
    return Tensors{ga, gb};
  });
}

}  // namespace

Tensor maximum(const Tensor& a, const Tensor& b) {
  return extremum("maximum", a, b, [](auto u, auto v) { return u >= v; });
}

Tensor minimum(const Tensor& a, const Tensor& b) {
  return extremum("minimum", a, b, [](auto u, auto v) { return u <= v; });
}

}  // namespace hf
