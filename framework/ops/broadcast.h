// Broadcasting: expand (a stride-0 view) and sum_to, its adjoint, which every broadcasting op uses to sum
// gradients back to an operand's shape.
#pragma once
#include "framework/core/tensor.h"

namespace hf {

// View of `x` broadcast to `shape` (NumPy rules; no copy).
Tensor expand(const Tensor& x, const Shape& shape);
// Sums `x` over the dimensions along which `shape` was broadcast to x's shape.
Tensor sum_to(const Tensor& x, const Shape& shape);

}  // namespace hf
