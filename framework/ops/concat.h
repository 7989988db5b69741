// Joining tensors: concat along an existing axis, stack along a new one.
#pragma once
#include "framework/core/tensor.h"

namespace hf {

// Same dtype and shapes except along `axis` (negative counts from the end).
Tensor concat(const Tensors& xs, int64_t axis);
// Same dtype and shape; the result has a new axis `axis` of size xs.size().
Tensor stack(const Tensors& xs, int64_t axis);

}  // namespace hf
