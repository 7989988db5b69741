// Differentiable 2-D convolutions on NCHW tensors of any strides (channels-last included): conv2d and
// conv_transpose2d, built from three primitives — the convolution, its input gradient and its weight gradient —
// whose backwards are made of each other, so derivatives of any order exist (R1 penalties, gradgradcheck).
// The kernels come from conv_backend() (ops/conv_kernels.h).
#pragma once
#include <cstdint>

#include "framework/ops/conv_kernels.h"

namespace hf {

// The same stride, padding and dilation on both axes.
Conv2dGeometry conv_geometry(int64_t stride = 1, int64_t padding = 0, int64_t dilation = 1, int64_t groups = 1);

// torch.nn.functional.conv2d: x [N, Cin, H, W], weight [Cout, Cin/groups, kh, kw], bias [Cout] or undefined
// -> [N, Cout, Ho, Wo] with Ho = (H + 2 pad_h - dilation_h (kh - 1) - 1) / stride_h + 1.
// (Geometries are passed by reference: GCC 12.2 with AVX-512 miscompiles passing a constant one by value.)
// With no graph recorded (inference) the bias is added in the kernel's pass over the output.
Tensor conv2d(const Tensor& x, const Tensor& weight, const Tensor& bias = Tensor(), const Conv2dGeometry& g = {});
// act(conv2d(x, weight, bias, g)), leaky_relu or prelu: with no graph recorded, bias and activation in the
// convolution's own pass (no temporaries); otherwise exactly that composition.
Tensor conv2d(const Tensor& x, const Tensor& weight, const Tensor& bias, const Conv2dGeometry& g,
              const ConvActivation& act);

// torch.nn.functional.conv_transpose2d: x [N, Cin, H, W], weight [Cin, Cout/groups, kh, kw], bias [Cout]
// -> [N, Cout, Ho, Wo] with Ho = (H - 1) stride - 2 padding + dilation (kh - 1) + output_padding + 1.
// It is the input gradient of the conv2d with that geometry; output_padding must be smaller than stride.
Tensor conv_transpose2d(const Tensor& x, const Tensor& weight, const Tensor& bias = Tensor(), int64_t stride = 1,
                        int64_t padding = 0, int64_t output_padding = 0, int64_t groups = 1, int64_t dilation = 1);
// Per-axis geometry (g.groups included) and output padding.
Tensor conv_transpose2d(const Tensor& x, const Tensor& weight, const Tensor& bias, const Conv2dGeometry& g,
                        int64_t output_padding_h, int64_t output_padding_w);

// The primitives. conv2d_nobias(x, w) = y; conv2d_input_grad(gy, w, shape of x) and
// conv2d_weight_grad(x, gy, shape of w) are its adjoints: <conv2d_nobias(x, w), gy> = <x, conv2d_input_grad(gy,
// w)> = <w, conv2d_weight_grad(x, gy)>. Each is bilinear, and its backward is made of the other two.
Tensor conv2d_nobias(const Tensor& x, const Tensor& weight, const Conv2dGeometry& g = {});
Tensor conv2d_input_grad(const Tensor& gy, const Tensor& weight, const Shape& input_shape,
                         const Conv2dGeometry& g = {});
Tensor conv2d_weight_grad(const Tensor& x, const Tensor& gy, const Shape& weight_shape,
                          const Conv2dGeometry& g = {});

}  // namespace hf
