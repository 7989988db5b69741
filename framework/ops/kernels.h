// Elementwise kernel helpers shared by the op families: map one, two or three (broadcast) tensors of the
// same floating dtype into a fresh contiguous tensor. Ops call these inside dispatch_float.
#pragma once
#include <algorithm>
#include <vector>

#include "framework/core/iter.h"
#include "framework/core/tensor.h"

namespace hf::kernels {

// A fresh dense tensor of `shape` (as many dims as ref) laid out in the memory order of ref's strides.
inline Tensor empty_like_order(const Tensor& ref, const Shape& shape, DType dtype) {
  if (ref.is_contiguous()) return Tensor::empty(shape, dtype);
  const size_t nd = shape.size();
  std::vector<size_t> order(nd);
  for (size_t i = 0; i < nd; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ref.strides()[a] > ref.strides()[b]; });
  Shape strides(nd);
  int64_t acc = 1;
  for (size_t i = nd; i-- > 0;) {
    strides[order[i]] = acc;
    acc *= shape[order[i]];
  }
  Tensor base = Tensor::empty({shape_numel(shape)}, dtype);
  return Tensor::make_view(base.storage(), 0, shape, strides, dtype);
}

// Like empty_like_order when ref has exactly `shape`, so layouts such as channels-last survive elementwise ops
// instead of being converted back to row-major; row-major otherwise.
inline Tensor empty_like_layout(const Tensor& ref, const Shape& shape, DType dtype) {
  return ref.shape() == shape ? empty_like_order(ref, shape, dtype) : Tensor::empty(shape, dtype);
}

// The operand whose layout an output of `shape` follows: the first with exactly that shape.
inline const Tensor& layout_ref(const Tensor& a, const Tensor& b, const Shape& shape) {
  return a.shape() == shape ? a : b;
}

template <typename T>
inline const T* base_ptr(const Tensor& t) {
  return static_cast<const T*>(t.storage()->data()) + t.offset();
}

// out[i] = f(x[i])
template <typename T, typename F>
Tensor map1(const Tensor& x, F f) {
  Tensor out = empty_like_layout(x, x.shape(), x.dtype());
  T* o = out.data<T>();
  const T* a = base_ptr<T>(x);
  for_each_run<2>(x.shape(), {out.strides(), x.strides()}, [&](const Offsets<2>& off, int64_t n, const Offsets<2>& s) {
    T* po = o + off[0];
    const T* pa = a + off[1];
    if (s[0] == 1 && s[1] == 1) {
      for (int64_t i = 0; i < n; ++i) po[i] = f(pa[i]);
    } else {
      for (int64_t i = 0; i < n; ++i) po[i * s[0]] = f(pa[i * s[1]]);
    }
  });
  return out;
}

// Broadcast shape of two operands of one floating dtype; throws naming `op` and both shapes otherwise.
inline Shape binary_shape(const char* op, const Tensor& a, const Tensor& b) {
  HF_CHECK(a.defined() && b.defined(), op, ": undefined operand");
  HF_CHECK(a.dtype() == b.dtype(), op, ": dtype mismatch between ", a.describe(), " and ", b.describe());
  return broadcast_shapes(a.shape(), b.shape(), op);
}

// The forward of a unary op: out = f(x) elementwise for a floating x (f takes and returns the element type).
template <typename F>
Tensor unary(const char* op, const Tensor& x, F f) {
  HF_CHECK(x.defined(), op, ": undefined input");
  return dispatch_float(x.dtype(), op, [&]<typename T>() { return map1<T>(x, [f](T v) { return f(v); }); });
}

// out[i] = f(x[i], y[i]) over the broadcast shape.
template <typename T, typename F>
Tensor map2(const Tensor& x, const Tensor& y, const Shape& shape, F f) {
  Tensor out = empty_like_layout(layout_ref(x, y, shape), shape, x.dtype());
  T* o = out.data<T>();
  const T* a = base_ptr<T>(x);
  const T* b = base_ptr<T>(y);
  Shape sa = broadcast_strides(x.shape(), x.strides(), shape);
  Shape sb = broadcast_strides(y.shape(), y.strides(), shape);
  for_each_run<3>(shape, {out.strides(), sa, sb}, [&](const Offsets<3>& off, int64_t n, const Offsets<3>& s) {
    T* po = o + off[0];
    const T* pa = a + off[1];
    const T* pb = b + off[2];
    if (s[0] == 1 && s[1] == 1 && s[2] == 1) {
      for (int64_t i = 0; i < n; ++i) po[i] = f(pa[i], pb[i]);
    } else if (s[0] == 1 && s[1] == 1 && s[2] == 0) {
      const T vb = *pb;
      for (int64_t i = 0; i < n; ++i) po[i] = f(pa[i], vb);
    } else {
      for (int64_t i = 0; i < n; ++i) po[i * s[0]] = f(pa[i * s[1]], pb[i * s[2]]);
    }
  });
  return out;
}

// out[i] = f(x[i], y[i], z[i]) over the broadcast shape; z may have any dtype Z (a mask, for one).
template <typename T, typename Z, typename F>
Tensor map3(const Tensor& x, const Tensor& y, const Tensor& z, const Shape& shape, DType out_dtype, F f) {
  Tensor out = empty_like_layout(layout_ref(x, layout_ref(y, z, shape), shape), shape, out_dtype);
  T* o = out.data<T>();
  const T* a = base_ptr<T>(x);
  const T* b = base_ptr<T>(y);
  const Z* c = base_ptr<Z>(z);
  Shape sa = broadcast_strides(x.shape(), x.strides(), shape);
  Shape sb = broadcast_strides(y.shape(), y.strides(), shape);
  Shape sc = broadcast_strides(z.shape(), z.strides(), shape);
  for_each_run<4>(shape, {out.strides(), sa, sb, sc}, [&](const Offsets<4>& off, int64_t n, const Offsets<4>& s) {
    T* po = o + off[0];
    const T* pa = a + off[1];
    const T* pb = b + off[2];
    const Z* pc = c + off[3];
    if (s[0] == 1 && s[1] == 1 && s[2] == 1 && s[3] == 1) {
      for (int64_t i = 0; i < n; ++i) po[i] = f(pa[i], pb[i], pc[i]);
    } else if (s[0] == 1 && s[1] == 1 && s[2] == 1 && s[3] == 0) {
      const Z vc = *pc;
      for (int64_t i = 0; i < n; ++i) po[i] = f(pa[i], pb[i], vc);
    } else {
      for (int64_t i = 0; i < n; ++i) po[i * s[0]] = f(pa[i * s[1]], pb[i * s[2]], pc[i * s[3]]);
    }
  });
  return out;
}

}  // namespace hf::kernels
