// The three kernels of a 2-D convolution — forward, input gradient (= transposed convolution) and weight
// gradient — behind one interface, with two implementations: the readable im2col + Eigen GEMM reference, and
// oneDNN. The differentiable ops (ops/conv.h) are built from these; tests compare the two implementations.
#pragma once
#include <cstdint>

#include "framework/core/tensor.h"

namespace hf {

struct Conv2dGeometry {
  int64_t stride_h = 1, stride_w = 1;
  int64_t pad_h = 0, pad_w = 0;
  int64_t dilation_h = 1, dilation_w = 1;
  int64_t groups = 1;
};

// Output spatial size of a convolution of `in` with kernel `k` along one axis.
inline int64_t conv_out_size(int64_t in, int64_t k, int64_t stride, int64_t pad, int64_t dilation) {
  return (in + 2 * pad - dilation * (k - 1) - 1) / stride + 1;
}

enum class ConvBackend { reference, onednn };

// x: [N, Cin, H, W] (any strides), w: [Cout, Cin/groups, kh, kw] -> y: [N, Cout, Ho, Wo]. No bias.
// gy: [N, Cout, Ho, Wo] -> gx with shape input_shape. x, gy -> gw with shape weight_shape.
// Inputs have one floating dtype; outputs are fresh tensors (the oneDNN kernels may return channels-last strides).
// An activation applied to a convolution's output: leaky ReLU (negative_slope 0: ReLU) or PReLU (slopes [Cout]
// or [1], learned).
struct ConvActivation {
  enum class Kind { none, leaky_relu, prelu };
  Kind kind = Kind::none;
  double negative_slope = 0;
  Tensor slopes;
  static ConvActivation leaky_relu(double negative_slope) { return {Kind::leaky_relu, negative_slope, Tensor()}; }
  static ConvActivation prelu(const Tensor& slopes) { return {Kind::prelu, 0, slopes}; }
};

// Inference only (no graph): y = act(conv(x, w) + bias), in one pass where the kernel can fuse them; bias [Cout]
// may be undefined.
struct ConvKernels {
  Tensor (*forward)(const Tensor& x, const Tensor& w, const Conv2dGeometry& g);
  Tensor (*forward_inference)(const Tensor& x, const Tensor& w, const Tensor& bias, const ConvActivation& act,
                              const Conv2dGeometry& g);
  Tensor (*backward_input)(const Tensor& gy, const Tensor& w, const Shape& input_shape, const Conv2dGeometry& g);
  Tensor (*backward_weight)(const Tensor& x, const Tensor& gy, const Shape& weight_shape, const Conv2dGeometry& g);
};

// The unfused epilogue on a fresh conv output y (any dense layout): y += bias in place, then the activation.
Tensor conv_epilogue(Tensor y, const Tensor& bias, const ConvActivation& act);

const ConvKernels& conv_reference_kernels();
// oneDNN kernels (float32 only; float64 falls back to the reference).
const ConvKernels& conv_onednn_kernels();

// The backend the conv ops use: HEADFORGE_CONV=reference|onednn at start-up (default onednn), or set here.
ConvBackend conv_backend();
void set_conv_backend(ConvBackend b);

}  // namespace hf
