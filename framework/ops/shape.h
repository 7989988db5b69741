// Shape ops: reshape, permute, transpose, squeeze/unsqueeze, slice (views where no copy is needed),
// contiguous, dtype cast.
#pragma once
#include <vector>

#include "framework/core/tensor.h"

namespace hf {

// New shape with the same number of elements; one entry may be -1. A view when x is contiguous.
Tensor reshape(const Tensor& x, const Shape& shape);
Tensor flatten(const Tensor& x, int64_t start_axis = 0, int64_t end_axis = -1);
Tensor permute(const Tensor& x, const std::vector<int64_t>& dims);
Tensor transpose(const Tensor& x, int64_t a, int64_t b);
Tensor unsqueeze(const Tensor& x, int64_t axis);
Tensor squeeze(const Tensor& x, int64_t axis);  // the axis must have size 1
// Elements start, start+step, ... < end along `axis` (negative start/end count from the end; clamped).
Tensor slice(const Tensor& x, int64_t axis, int64_t start, int64_t end, int64_t step = 1);
// The adjoint of slice: zeros of `input_shape` with `g` written where slice would read.
Tensor slice_backward(const Tensor& g, const Shape& input_shape, int64_t axis, int64_t start, int64_t end,
                      int64_t step);
Tensor select(const Tensor& x, int64_t axis, int64_t index);  // slice of one element, axis removed
Tensor contiguous(const Tensor& x);                           // x itself when already contiguous
Tensor to_dtype(const Tensor& x, DType dtype);                // cast; differentiable between float types

}  // namespace hf
