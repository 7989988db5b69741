#include "framework/ops/shape.h"

#include <algorithm>

#include "framework/autograd/node.h"

namespace hf {

Tensor contiguous(const Tensor& x) {
  if (x.is_contiguous()) return x;
  Tensor y = x.contiguous_copy();
  return record("contiguous", {x}, y, {}, [](const BackwardContext& c) { return Tensors{c.grad()}; });
}

Tensor reshape(const Tensor& x, const Shape& shape_in) {
  Shape shape = shape_in;
  int64_t known = 1, infer = -1;
  for (size_t i = 0; i < shape.size(); ++i) {
    if (shape[i] == -1) {
      HF_CHECK(infer < 0, "reshape: more than one -1 in ", shape_str(shape_in));
      infer = static_cast<int64_t>(i);
    } else {
      HF_CHECK(shape[i] >= 0, "reshape: negative size in ", shape_str(shape_in));
      known *= shape[i];
    }
  }
  if (infer >= 0) {
    HF_CHECK(known > 0 && x.numel() % known == 0, "reshape: cannot reshape ", x.describe(), " to ",
             shape_str(shape_in));
    shape[infer] = x.numel() / known;
  }
  HF_CHECK(shape_numel(shape) == x.numel(), "reshape: cannot reshape ", x.describe(), " (", x.numel(),
           " elements) to ", shape_str(shape_in));
  if (shape == x.shape()) return x;
  Tensor src;
  {
    GradModeGuard no_grad(false);
    src = x.is_contiguous() ? x : x.contiguous_copy();
  }
  Tensor y = Tensor::make_view(src.storage(), src.offset(), shape, contiguous_strides(shape), x.dtype());
  Shape orig = x.shape();
  return record("reshape", {x}, y, {}, [orig](const BackwardContext& c) { return Tensors{reshape(c.grad(), orig)}; });
}

Tensor flatten(const Tensor& x, int64_t start_axis, int64_t end_axis) {
  if (x.dim() == 0) return reshape(x, {1});
  int64_t s = wrap_axis(start_axis, x.dim(), "flatten"), e = wrap_axis(end_axis, x.dim(), "flatten");
  HF_CHECK(s <= e, "flatten: start axis ", start_axis, " after end axis ", end_axis);
  Shape shape(x.shape().begin(), x.shape().begin() + s);
  int64_t n = 1;
  for (int64_t i = s; i <= e; ++i) n *= x.shape()[i];
  shape.push_back(n);
  shape.insert(shape.end(), x.shape().begin() + e + 1, x.shape().end());
  return reshape(x, shape);
}

Tensor permute(const Tensor& x, const std::vector<int64_t>& dims) {
  const int64_t nd = x.dim();
  HF_CHECK(static_cast<int64_t>(dims.size()) == nd, "permute: ", dims.size(), " dims given for ", x.describe());
  std::vector<int64_t> d(dims.size()), inverse(dims.size());
  std::vector<bool> used(dims.size(), false);
  for (int64_t i = 0; i < nd; ++i) {
    d[i] = wrap_axis(dims[i], nd, "permute");
    HF_CHECK(!used[d[i]], "permute: axis ", dims[i], " repeated for ", x.describe());
    used[d[i]] = true;
    inverse[d[i]] = i;
  }
  bool identity = true;
  for (int64_t i = 0; i < nd; ++i) identity = identity && d[i] == i;
  if (identity) return x;
  Shape shape(nd), strides(nd);
  for (int64_t i = 0; i < nd; ++i) {
    shape[i] = x.shape()[d[i]];
    strides[i] = x.strides()[d[i]];
  }
  Tensor y = Tensor::make_view(x.storage(), x.offset(), shape, strides, x.dtype());
  return record("permute", {x}, y, {}, [inverse](const BackwardContext& c) {
    return Tensors{permute(c.grad(), inverse)};
  });
}

Tensor transpose(const Tensor& x, int64_t a, int64_t b) {
  std::vector<int64_t> d(x.dim());
  for (int64_t i = 0; i < x.dim(); ++i) d[i] = i;
  std::swap(d[wrap_axis(a, x.dim(), "transpose")], d[wrap_axis(b, x.dim(), "transpose")]);
  return permute(x, d);
}

Tensor unsqueeze(const Tensor& x, int64_t axis) {
  HF_CHECK(axis >= -(x.dim() + 1) && axis <= x.dim(), "unsqueeze: axis ", axis, " out of range for ", x.describe());
  if (axis < 0) axis += x.dim() + 1;
  // Always a view (even of a non-contiguous x): a size-1 axis needs no data movement.
  Shape s = x.shape(), st = x.strides();
  s.insert(s.begin() + axis, 1);
  st.insert(st.begin() + axis, axis < x.dim() ? x.strides()[axis] * x.shape()[axis] : 1);
  Tensor y = Tensor::make_view(x.storage(), x.offset(), s, st, x.dtype());
  return record("unsqueeze", {x}, y, {}, [axis](const BackwardContext& c) { return Tensors{squeeze(c.grad(), axis)}; });
}

Tensor squeeze(const Tensor& x, int64_t axis) {
  HF_CHECK(x.dim() > 0, "squeeze: cannot squeeze a 0-d tensor ", x.describe());
  int64_t a = wrap_axis(axis, x.dim(), "squeeze");
  HF_CHECK(x.shape()[a] == 1, "squeeze: axis ", axis, " of ", x.describe(), " has size ", x.shape()[a], ", not 1");
  Shape s = x.shape(), st = x.strides();
  s.erase(s.begin() + a);
  st.erase(st.begin() + a);
  Tensor y = Tensor::make_view(x.storage(), x.offset(), s, st, x.dtype());
  return record("squeeze", {x}, y, {}, [a](const BackwardContext& c) { return Tensors{unsqueeze(c.grad(), a)}; });
}

namespace {

struct SliceRange {
  int64_t axis, start, count, step;
};

SliceRange slice_range(const Shape& shape, int64_t axis_in, int64_t start, int64_t end, int64_t step, const char* op) {
  int64_t axis = wrap_axis(axis_in, static_cast<int64_t>(shape.size()), op);
  HF_CHECK(step > 0, op, ": step must be positive, got ", step);
  const int64_t n = shape[axis];
  if (start < 0) start += n;
  if (end < 0) end += n;
  start = std::clamp<int64_t>(start, 0, n);
  end = std::clamp<int64_t>(end, start, n);
  return {axis, start, (end - start + step - 1) / step, step};
}

}  // namespace

Tensor slice(const Tensor& x, int64_t axis_in, int64_t start_in, int64_t end_in, int64_t step) {
  HF_CHECK(x.dim() > 0, "slice: cannot slice a 0-d tensor");
  SliceRange r = slice_range(x.shape(), axis_in, start_in, end_in, step, "slice");
  if (r.start == 0 && r.count == x.shape()[r.axis] && r.step == 1) return x;
  Shape shape = x.shape(), strides = x.strides();
  shape[r.axis] = r.count;
  strides[r.axis] *= r.step;
  Tensor y = Tensor::make_view(x.storage(), x.offset() + r.start * x.strides()[r.axis], shape, strides, x.dtype());
  Shape in_shape = x.shape();
  return record("slice", {x}, y, {}, [in_shape, r](const BackwardContext& c) {
    return Tensors{slice_backward(c.grad(), in_shape, r.axis, r.start, r.start + r.count * r.step, r.step)};
  });
}

Tensor slice_backward(const Tensor& g, const Shape& input_shape, int64_t axis_in, int64_t start_in, int64_t end_in,
                      int64_t step) {
  SliceRange r = slice_range(input_shape, axis_in, start_in, end_in, step, "slice_backward");
  Shape expect = input_shape;
  expect[r.axis] = r.count;
  HF_CHECK(g.shape() == expect, "slice_backward: gradient ", g.describe(), " does not match the slice shape ",
           shape_str(expect));
  Tensor y = Tensor::zeros(input_shape, g.dtype());
  {
    GradModeGuard no_grad(false);
    Shape strides = y.strides();
    int64_t off = r.start * strides[r.axis];
    strides[r.axis] *= r.step;
    Tensor::make_view(y.storage(), off, expect, strides, y.dtype()).copy_(g);
  }
  return record("slice_backward", {g}, y, {}, [r](const BackwardContext& c) {
    return Tensors{slice(c.grad(), r.axis, r.start, r.start + r.count * r.step, r.step)};
  });
}

Tensor select(const Tensor& x, int64_t axis, int64_t index) {
  int64_t a = wrap_axis(axis, x.dim(), "select");
  int64_t n = x.shape()[a];
  HF_CHECK(index >= -n && index < n, "select: index ", index, " out of range for axis ", axis, " of ", x.describe());
  if (index < 0) index += n;
  return squeeze(slice(x, a, index, index + 1), a);
}

Tensor to_dtype(const Tensor& x, DType dtype) {
  if (x.dtype() == dtype) return x;
  Tensor y = Tensor::empty(x.shape(), dtype);
  {
    GradModeGuard no_grad(false);
    y.copy_(x);
  }
  if (!is_floating(dtype) || !is_floating(x.dtype())) return y;
  DType from = x.dtype();
  return record("to_dtype", {x}, y, {}, [from](const BackwardContext& c) { return Tensors{to_dtype(c.grad(), from)}; });
}

}  // namespace hf
