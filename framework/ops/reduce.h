// Reductions over axes, with keepdim: sum (a primitive), mean, max and var (built from primitives).
// Sums run in a fixed block order, so results do not depend on the thread count.
#pragma once
#include <vector>

#include "framework/core/tensor.h"

namespace hf {

// Sum over `axes` (negative allowed; empty = all axes).
Tensor sum(const Tensor& x, const std::vector<int64_t>& axes, bool keepdim = false);
Tensor sum(const Tensor& x);  // over everything, a 0-d tensor
Tensor mean(const Tensor& x, const std::vector<int64_t>& axes, bool keepdim = false);
Tensor mean(const Tensor& x);
// Maximum over `axes`; the gradient goes to the first maximal element of each reduced group.
Tensor max(const Tensor& x, const std::vector<int64_t>& axes, bool keepdim = false);
Tensor max(const Tensor& x);
// Variance over `axes` with `correction` (1: unbiased, as torch.var's default; 0: population).
Tensor var(const Tensor& x, const std::vector<int64_t>& axes, bool keepdim = false, int64_t correction = 1);

// Sorted, wrapped, de-duplicated axes (all axes when empty); throws naming `op` on a bad axis.
std::vector<int64_t> normalize_axes(const std::vector<int64_t>& axes, int64_t ndim, const char* op);
// Shape after reducing `axes` (kept as 1 when keepdim).
Shape reduced_shape(const Shape& shape, const std::vector<int64_t>& axes, bool keepdim);

}  // namespace hf
