#include "framework/ops/arith.h"

#include "framework/autograd/node.h"
#include "framework/ops/broadcast.h"
#include "framework/ops/kernels.h"

namespace hf {

namespace {

template <typename F>
Tensor binary(const char* op, const Tensor& a, const Tensor& b, F f) {
  Shape shape = kernels::binary_shape(op, a, b);
  return dispatch_float(a.dtype(), op, [&]<typename T>() { return kernels::map2<T>(a, b, shape, f); });
}

}  // namespace

Tensor add(const Tensor& a, const Tensor& b) {
  Tensor y = binary("add", a, b, [](auto x, auto z) { return x + z; });
  Shape sa = a.shape(), sb = b.shape();
  return record("add", {a, b}, y, {}, [sa, sb](const BackwardContext& c) {
    return Tensors{c.needs_input_grad(0) ? sum_to(c.grad(), sa) : Tensor(),
                   c.needs_input_grad(1) ? sum_to(c.grad(), sb) : Tensor()};
  });
}

Tensor sub(const Tensor& a, const Tensor& b) {
  Tensor y = binary("sub", a, b, [](auto x, auto z) { return x - z; });
  Shape sa = a.shape(), sb = b.shape();
  return record("sub", {a, b}, y, {}, [sa, sb](const BackwardContext& c) {
    return Tensors{c.needs_input_grad(0) ? sum_to(c.grad(), sa) : Tensor(),
                   c.needs_input_grad(1) ? sum_to(neg(c.grad()), sb) : Tensor()};
  });
}

Tensor mul(const Tensor& a, const Tensor& b) {
  Tensor y = binary("mul", a, b, [](auto x, auto z) { return x * z; });
  Shape sa = a.shape(), sb = b.shape();
  return record("mul", {a, b}, y, {a, b}, [sa, sb](const BackwardContext& c) {
    Tensor ga, gb;
    if (c.needs_input_grad(0)) ga = sum_to(c.grad() * c.saved(1), sa);
    if (c.needs_input_grad(1)) gb = sum_to(c.grad() * c.saved(0), sb);
    return Tensors{ga, gb};
  });
}

Tensor div(const Tensor& a, const Tensor& b) {
  Tensor y = binary("div", a, b, [](auto x, auto z) { return x / z; });
  Shape sa = a.shape(), sb = b.shape();
  return record("div", {a, b}, y, {a, b}, [sa, sb](const BackwardContext& c) {
    Tensor ga, gb;
    Tensor bv = c.saved(1);
    if (c.needs_input_grad(0)) ga = sum_to(c.grad() / bv, sa);
    if (c.needs_input_grad(1)) gb = sum_to(neg(c.grad() * c.saved(0) / (bv * bv)), sb);
    return Tensors{ga, gb};
  });
}

Tensor mul(const Tensor& a, double s) {
  Tensor y = dispatch_float(a.dtype(), "mul", [&]<typename T>() {
    const T v = static_cast<T>(s);
    return kernels::map1<T>(a, [v](T x) { return x * v; });
  });
  return record("mul_scalar", {a}, y, {}, [s](const BackwardContext& c) { return Tensors{mul(c.grad(), s)}; });
}

Tensor add(const Tensor& a, double s) {
  Tensor y = dispatch_float(a.dtype(), "add", [&]<typename T>() {
    const T v = static_cast<T>(s);
    return kernels::map1<T>(a, [v](T x) { return x + v; });
  });
  return record("add_scalar", {a}, y, {}, [](const BackwardContext& c) { return Tensors{c.grad()}; });
}

Tensor neg(const Tensor& a) {
  Tensor y = dispatch_float(a.dtype(), "neg", [&]<typename T>() { return kernels::map1<T>(a, [](T x) { return -x; }); });
  return record("neg", {a}, y, {}, [](const BackwardContext& c) { return Tensors{neg(c.grad())}; });
}

Tensor rsub(double s, const Tensor& a) { return add(neg(a), s); }

Tensor rdiv(double s, const Tensor& a) {
  Tensor y = dispatch_float(a.dtype(), "rdiv", [&]<typename T>() {
    const T v = static_cast<T>(s);
    return kernels::map1<T>(a, [v](T x) { return v / x; });
  });
  // d(s/a) = -(s/a) / a
  return record("rdiv", {a}, y, {a, y}, [](const BackwardContext& c) {
    return Tensors{neg(c.grad() * c.saved(1) / c.saved(0))};
  });
}

}  // namespace hf
