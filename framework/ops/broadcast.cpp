#include "framework/ops/broadcast.h"

#include "framework/autograd/node.h"
#include "framework/core/iter.h"
#include "framework/ops/reduce.h"
#include "framework/ops/shape.h"

namespace hf {

Tensor expand(const Tensor& x, const Shape& shape) {
  HF_CHECK(broadcast_shapes(x.shape(), shape, "expand") == shape, "expand: ", x.describe(),
           " cannot be broadcast to ", shape_str(shape));
  if (x.shape() == shape) return x;
  Tensor y = Tensor::make_view(x.storage(), x.offset(), shape, broadcast_strides(x.shape(), x.strides(), shape),
                               x.dtype());
  Shape orig = x.shape();
  return record("expand", {x}, y, {}, [orig](const BackwardContext& c) { return Tensors{sum_to(c.grad(), orig)}; });
}

Tensor sum_to(const Tensor& x, const Shape& shape) {
  if (x.shape() == shape) return x;
  HF_CHECK(broadcast_shapes(shape, x.shape(), "sum_to") == x.shape(), "sum_to: ", x.describe(),
           " is not a broadcast of ", shape_str(shape));
  const size_t lead = x.shape().size() - shape.size();
  std::vector<int64_t> axes;
  for (size_t i = 0; i < x.shape().size(); ++i)
    if (i < lead || (shape[i - lead] == 1 && x.shape()[i] != 1)) axes.push_back(static_cast<int64_t>(i));
  return reshape(sum(x, axes, /*keepdim=*/true), shape);
}

}  // namespace hf
