// 2-D pooling over NCHW tensors of any strides (channels-last included; outputs keep the input's memory order),
// with torch.nn.functional semantics. Each op is a linear map paired with its adjoint as the backward, and each
// adjoint's backward is the op again, so derivatives of any order come for free.
#pragma once
#include <array>
#include <cstdint>
#include <utility>

#include "framework/core/tensor.h"

namespace hf {

// Per-axis {h, w}. A stride entry of -1 means "= kernel". Padding must be at most half the kernel (as torch).
// count_include_pad: the divisor counts the zero padding (but never the part of a ceil-mode window that hangs
// past the padded input); otherwise only the input elements in the window.
Tensor avg_pool2d(const Tensor& x, int64_t kernel, int64_t stride = -1, int64_t padding = 0,
                  bool count_include_pad = true, bool ceil_mode = false);
Tensor avg_pool2d(const Tensor& x, std::array<int64_t, 2> kernel, std::array<int64_t, 2> stride,
                  std::array<int64_t, 2> padding, bool count_include_pad = true, bool ceil_mode = false);
// The adjoint of avg_pool2d: spreads each g[o] / divisor(o) over window o of a zero tensor of input_shape.
Tensor avg_pool2d_backward(const Tensor& g, const Shape& input_shape, std::array<int64_t, 2> kernel,
                           std::array<int64_t, 2> stride, std::array<int64_t, 2> padding,
                           bool count_include_pad = true, bool ceil_mode = false);

// Max over each window (padding counts as -inf; the first maximum in row-major window order wins; NaN
// propagates). The gradient goes to the winning element.
Tensor max_pool2d(const Tensor& x, int64_t kernel, int64_t stride = -1, int64_t padding = 0, bool ceil_mode = false);
Tensor max_pool2d(const Tensor& x, std::array<int64_t, 2> kernel, std::array<int64_t, 2> stride,
                  std::array<int64_t, 2> padding, bool ceil_mode = false);
// Values and int64 argmax indices into each flattened H·W input plane (as torch's return_indices=True).
std::pair<Tensor, Tensor> max_pool2d_with_indices(const Tensor& x, std::array<int64_t, 2> kernel,
                                                  std::array<int64_t, 2> stride, std::array<int64_t, 2> padding,
                                                  bool ceil_mode = false);
// The adjoint of plane_gather: a zero tensor of input_shape [N, C, H, W] with every g[n, c, ...] added at
// indices[n, c, ...] of plane (n, c). indices: int64 of g's shape, in [0, H·W).
Tensor max_pool2d_backward(const Tensor& g, const Tensor& indices, const Shape& input_shape);
// y[n, c, ...] = x[n, c] (flattened H·W) at indices[n, c, ...]; the linear map max pooling applies once its
// indices are known. x: [N, C, H, W]; indices: int64 [N, C, Ho, Wo].
Tensor plane_gather(const Tensor& x, const Tensor& indices);

}  // namespace hf
