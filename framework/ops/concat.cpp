#include "framework/ops/concat.h"

#include <algorithm>
#include <numeric>

#include "framework/autograd/node.h"
#include "framework/ops/kernels.h"
#include "framework/ops/shape.h"

namespace hf {

namespace {

// The dims of t from the largest stride to the smallest (ties in dim order): its memory order.
std::vector<int64_t> memory_order(const Tensor& t) {
  std::vector<int64_t> order(static_cast<size_t>(t.dim()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int64_t a, int64_t b) { return t.strides()[a] > t.strides()[b]; });
  return order;
}

}  // namespace

Tensor concat(const Tensors& xs, int64_t axis_in) {
  HF_CHECK(!xs.empty(), "concat: no tensors given");
  for (size_t i = 0; i < xs.size(); ++i) HF_CHECK(xs[i].defined(), "concat: tensor ", i, " is undefined");
  const Tensor& first = xs[0];
  HF_CHECK(first.dim() > 0, "concat: cannot concatenate 0-d tensors (", first.describe(), "); use stack");
  const int64_t axis = wrap_axis(axis_in, first.dim(), "concat");
  Shape out_shape = first.shape();
  out_shape[axis] = 0;
  std::vector<int64_t> sizes;
  for (size_t i = 0; i < xs.size(); ++i) {
    const Tensor& t = xs[i];
    HF_CHECK(t.dtype() == first.dtype(), "concat: tensor ", i, " is ", t.describe(), " but tensor 0 is ",
             first.describe(), " (dtypes differ)");
    bool ok = t.dim() == first.dim();
    for (int64_t d = 0; ok && d < t.dim(); ++d) ok = d == axis || t.shape()[d] == first.shape()[d];
    HF_CHECK(ok, "concat: tensor ", i, " is ", t.describe(), " but tensor 0 is ", first.describe(),
             "; shapes must match except along axis ", axis);
    sizes.push_back(t.shape()[axis]);
    out_shape[axis] += t.shape()[axis];
  }
  // Inputs of one memory order give an output of that order (channels-last stays channels-last, so the next conv
  // reads it without a reorder, as torch.cat keeps a shared memory format); mixed orders give row-major.
  bool one_order = !first.is_contiguous();
  const std::vector<int64_t> order = memory_order(first);
  for (size_t i = 1; one_order && i < xs.size(); ++i) one_order = memory_order(xs[i]) == order;
  Tensor y = one_order ? kernels::empty_like_order(first, out_shape, first.dtype())
                       : Tensor::empty(out_shape, first.dtype());
  {
    GradModeGuard no_grad(false);
    int64_t off = 0;
    for (size_t i = 0; i < xs.size(); ++i) {
      Shape part = out_shape;
      part[axis] = sizes[i];
      Tensor::make_view(y.storage(), off * y.strides()[axis], part, y.strides(), y.dtype()).copy_(xs[i]);
      off += sizes[i];
    }
  }
  return record("concat", xs, y, {}, [axis, sizes](const BackwardContext& c) {
    Tensors gs(sizes.size());
    int64_t off = 0;
    for (size_t i = 0; i < sizes.size(); ++i) {
      if (c.needs_input_grad(i)) gs[i] = slice(c.grad(), axis, off, off + sizes[i]);
      off += sizes[i];
    }
    return gs;
  });
}

Tensor stack(const Tensors& xs, int64_t axis) {
  HF_CHECK(!xs.empty(), "stack: no tensors given");
  for (size_t i = 0; i < xs.size(); ++i) {
    HF_CHECK(xs[i].defined(), "stack: tensor ", i, " is undefined");
    HF_CHECK(xs[i].shape() == xs[0].shape() && xs[i].dtype() == xs[0].dtype(), "stack: tensor ", i, " is ",
             xs[i].describe(), " but tensor 0 is ", xs[0].describe(), "; all must match");
  }
  const int64_t nd = xs[0].dim() + 1;
  HF_CHECK(axis >= -nd && axis < nd, "stack: axis ", axis, " out of range for stacking ", xs[0].describe());
  if (axis < 0) axis += nd;
  Tensors parts;
  for (const Tensor& t : xs) parts.push_back(unsqueeze(t, axis));
  return concat(parts, axis);
}

}  // namespace hf
