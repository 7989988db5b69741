#include "framework/ops/index.h"

#include <algorithm>
#include <array>

#include "framework/autograd/node.h"
#include "framework/core/threads.h"
#include "framework/ops/shape.h"

namespace hf {

namespace {

// Contiguous copy without autograd (or x itself when already contiguous).
Tensor dense(const Tensor& x) {
  GradModeGuard no_grad(false);
  return x.is_contiguous() ? x : x.contiguous_copy();
}

// The index as contiguous int64 values, each checked against [0, n).
Tensor checked_index(const Tensor& index, int64_t n, const char* op, const Tensor& x, int64_t axis) {
  HF_CHECK(index.defined(), op, ": undefined index");
  HF_CHECK(index.dtype() == DType::i64, op, ": index must be int64, got ", index.describe());
  Tensor idx = dense(index);
  const int64_t* p = idx.data<int64_t>();
  for (int64_t i = 0, m = idx.numel(); i < m; ++i)
    HF_CHECK(p[i] >= 0 && p[i] < n, op, ": index ", p[i], " out of range [0, ", n, ") for axis ", axis, " of ",
             x.describe());
  return idx;
}

// x viewed as [outer, n, inner] around `axis`.
struct AxisSplit {
  int64_t outer = 1, n = 1, inner = 1;
};

AxisSplit split_at(const Shape& shape, int64_t axis) {
  AxisSplit s;
  for (int64_t d = 0; d < axis; ++d) s.outer *= shape[d];
  s.n = shape.empty() ? 1 : shape[axis];
  for (size_t d = axis + 1; d < shape.size(); ++d) s.inner *= shape[d];
  return s;
}

constexpr int64_t kParallelMin = 1 << 15;

// Visits every fibre of `fshape` along `axis` (all coordinates but the axis fixed), in parallel: body(offsets)
// gets each operand's element offset of the fibre start, from its contiguous-layout strides `st`.
template <size_t N, typename Body>
void for_each_fibre(const Shape& fshape, int64_t axis, const std::array<Shape, N>& st, Body&& body) {
  const int64_t len = fshape.empty() ? 1 : fshape[axis];
  const int64_t total = shape_numel(fshape);
  if (total == 0) return;
  const int64_t fibres = total / len;
  parallel_for(fibres, [&](int64_t f) {
    std::array<int64_t, N> off{};
    for (int64_t d = static_cast<int64_t>(fshape.size()) - 1; d >= 0; --d) {
      if (d == axis) continue;
      const int64_t i = f % fshape[d];
      f /= fshape[d];
      for (size_t k = 0; k < N; ++k) off[k] += i * st[k][d];
    }
    body(off);
  }, total >= kParallelMin);
}

// Strides for a 0-d tensor treated as 1-d of one element, so the loops above need no special case.
Shape axis_strides(const Tensor& t) { return t.dim() == 0 ? Shape{1} : contiguous_strides(t.shape()); }
Shape axis_shape(const Tensor& t) { return t.dim() == 0 ? Shape{1} : t.shape(); }

void check_same_dtype(const Tensor& a, const Tensor& b, const char* op) {
  HF_CHECK(a.dtype() == b.dtype(), op, ": dtype mismatch between ", a.describe(), " and ", b.describe());
}

}  // namespace

Tensor index_select(const Tensor& x, int64_t axis_in, const Tensor& index) {
  HF_CHECK(x.defined(), "index_select: undefined input");
  HF_CHECK(x.dim() > 0, "index_select: cannot index a 0-d tensor ", x.describe());
  const int64_t axis = wrap_axis(axis_in, x.dim(), "index_select");
  HF_CHECK(index.defined() && index.dim() == 1, "index_select: index must be 1-D, got ", index.describe());
  Tensor idx = checked_index(index, x.shape()[axis], "index_select", x, axis);
  const AxisSplit s = split_at(x.shape(), axis);
  const int64_t m = idx.numel();
  Shape out_shape = x.shape();
  out_shape[axis] = m;
  Tensor src = dense(x);
  Tensor y = Tensor::empty(out_shape, x.dtype());
  dispatch_all(x.dtype(), [&]<typename T>() {
    const T* in = src.data<T>();
    T* out = y.data<T>();
    const int64_t* ip = idx.data<int64_t>();
    // Each (outer, j) writes its own output row: race-free.
    parallel_for(s.outer * m, [&](int64_t u) {
      const int64_t o = u / m, j = u % m;
      std::copy_n(in + (o * s.n + ip[j]) * s.inner, s.inner, out + u * s.inner);
    }, y.numel() >= kParallelMin);
  });
  Shape in_shape = x.shape();
  DType dt = x.dtype();
  return record("index_select", {x}, y, {idx}, [axis, in_shape, dt](const BackwardContext& c) {
    return Tensors{index_add(Tensor::zeros(in_shape, dt), axis, c.saved(0), c.grad())};
  });
}

Tensor index_add(const Tensor& x, int64_t axis_in, const Tensor& index, const Tensor& source) {
  HF_CHECK(x.defined() && source.defined(), "index_add: undefined operand");
  HF_CHECK(x.dim() > 0, "index_add: cannot index a 0-d tensor ", x.describe());
  const int64_t axis = wrap_axis(axis_in, x.dim(), "index_add");
  check_same_dtype(x, source, "index_add");
  HF_CHECK(index.defined() && index.dim() == 1, "index_add: index must be 1-D, got ", index.describe());
  Tensor idx = checked_index(index, x.shape()[axis], "index_add", x, axis);
  const int64_t m = idx.numel();
  Shape expect = x.shape();
  expect[axis] = m;
  HF_CHECK(source.shape() == expect, "index_add: source ", source.describe(), " does not match ", x.describe(),
           " with ", m, " indices along axis ", axis, " (expected ", shape_str(expect), ")");
  const AxisSplit s = split_at(x.shape(), axis);
  Tensor src = dense(source);
  Tensor y = x.contiguous_copy();
  dispatch_all(x.dtype(), [&]<typename T>() {
    const T* sp = src.data<T>();
    T* out = y.data<T>();
    const int64_t* ip = idx.data<int64_t>();
    // Split over outer rows and chunks of the inner extent (disjoint writes); within each, indices in order.
    constexpr int64_t kChunk = 1024;
    const int64_t nchunks = (s.inner + kChunk - 1) / kChunk;
    parallel_for(s.outer * nchunks, [&](int64_t u) {
      const int64_t o = u / nchunks, c0 = (u % nchunks) * kChunk, c1 = std::min(s.inner, c0 + kChunk);
      for (int64_t j = 0; j < m; ++j) {
        T* dst = out + (o * s.n + ip[j]) * s.inner;
        const T* row = sp + (o * m + j) * s.inner;
        for (int64_t i = c0; i < c1; ++i) dst[i] += row[i];
      }
    }, s.outer * m * s.inner >= kParallelMin);
  });
  return record("index_add", {x, source}, y, {idx}, [axis](const BackwardContext& c) {
    Tensor gs;
    if (c.needs_input_grad(1)) gs = index_select(c.grad(), axis, c.saved(0));
    return Tensors{c.needs_input_grad(0) ? c.grad() : Tensor(), gs};
  });
}

namespace {

// Common checks of gather / scatter_add: int64 index of x's rank, no larger than `bound` off the axis.
void check_gather_index(const Tensor& x, int64_t axis, const Tensor& index, const char* op) {
  HF_CHECK(index.defined(), op, ": undefined index");
  HF_CHECK(index.dtype() == DType::i64, op, ": index must be int64, got ", index.describe());
  HF_CHECK(index.dim() == x.dim(), op, ": index ", index.describe(), " must have the rank of ", x.describe());
  for (int64_t d = 0; d < x.dim(); ++d)
    HF_CHECK(d == axis || index.shape()[d] <= x.shape()[d], op, ": index ", index.describe(),
             " is larger than ", x.describe(), " in dimension ", d);
}

// Zeros of `shape` with t (no larger in any dimension) in the leading corner; differentiable.
Tensor embed_corner(const Tensor& t, const Shape& shape) {
  Tensor out = t;
  Shape cur = t.shape();
  for (size_t d = 0; d < shape.size(); ++d) {
    if (cur[d] == shape[d]) continue;
    const int64_t n = cur[d];
    cur[d] = shape[d];
    out = slice_backward(out, cur, static_cast<int64_t>(d), 0, n, 1);
  }
  return out;
}

}  // namespace

Tensor gather(const Tensor& x, int64_t axis_in, const Tensor& index) {
  HF_CHECK(x.defined(), "gather: undefined input");
  const int64_t axis = wrap_axis(axis_in, x.dim(), "gather");
  check_gather_index(x, axis, index, "gather");
  Tensor idx = checked_index(index, x.dim() == 0 ? 1 : x.shape()[axis], "gather", x, axis);
  Tensor src = dense(x);
  Tensor y = Tensor::empty(index.shape(), x.dtype());
  const Shape ishape = axis_shape(idx);
  const Shape xs = axis_strides(src), is = axis_strides(idx);
  const int64_t len = ishape[axis];
  dispatch_all(x.dtype(), [&]<typename T>() {
    const T* in = src.data<T>();
    T* out = y.data<T>();
    const int64_t* ip = idx.data<int64_t>();
    // Each fibre writes its own outputs: race-free. Index and output share a layout.
    for_each_fibre<2>(ishape, axis, {is, xs}, [&](const std::array<int64_t, 2>& off) {
      for (int64_t k = 0; k < len; ++k) {
        const int64_t p = off[0] + k * is[axis];
        out[p] = in[off[1] + ip[p] * xs[axis]];
      }
    });
  });
  Shape in_shape = x.shape();
  DType dt = x.dtype();
  return record("gather", {x}, y, {idx}, [axis, in_shape, dt](const BackwardContext& c) {
    return Tensors{scatter_add(Tensor::zeros(in_shape, dt), axis, c.saved(0), c.grad())};
  });
}

Tensor scatter_add(const Tensor& x, int64_t axis_in, const Tensor& index, const Tensor& src_in) {
  HF_CHECK(x.defined() && src_in.defined(), "scatter_add: undefined operand");
  const int64_t axis = wrap_axis(axis_in, x.dim(), "scatter_add");
  check_same_dtype(x, src_in, "scatter_add");
  check_gather_index(x, axis, index, "scatter_add");
  HF_CHECK(src_in.dim() == x.dim(), "scatter_add: src ", src_in.describe(), " must have the rank of ", x.describe());
  for (int64_t d = 0; d < index.dim(); ++d)
    HF_CHECK(index.shape()[d] <= src_in.shape()[d], "scatter_add: index ", index.describe(), " is larger than src ",
             src_in.describe(), " in dimension ", d);
  Tensor idx = checked_index(index, x.dim() == 0 ? 1 : x.shape()[axis], "scatter_add", x, axis);
  Tensor src = dense(src_in);
  Tensor y = x.contiguous_copy();
  const Shape ishape = axis_shape(idx);
  const Shape ys = axis_strides(y), is = axis_strides(idx), ss = axis_strides(src);
  const int64_t len = ishape[axis];
  dispatch_all(x.dtype(), [&]<typename T>() {
    const T* sp = src.data<T>();
    T* out = y.data<T>();
    const int64_t* ip = idx.data<int64_t>();
    // Fibres along the axis write disjoint output fibres (their other coordinates differ): race-free, and
    // each output element is accumulated in index order.
    for_each_fibre<3>(ishape, axis, {is, ys, ss}, [&](const std::array<int64_t, 3>& off) {
      for (int64_t k = 0; k < len; ++k)
        out[off[1] + ip[off[0] + k * is[axis]] * ys[axis]] += sp[off[2] + k * ss[axis]];
    });
  });
  Shape src_shape = src_in.shape();
  return record("scatter_add", {x, src_in}, y, {idx}, [axis, src_shape](const BackwardContext& c) {
    Tensor gs;
    if (c.needs_input_grad(1)) gs = embed_corner(gather(c.grad(), axis, c.saved(0)), src_shape);
    return Tensors{c.needs_input_grad(0) ? c.grad() : Tensor(), gs};
  });
}

}  // namespace hf
