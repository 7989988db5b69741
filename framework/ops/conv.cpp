#include "framework/ops/conv.h"

#include <atomic>
#include <cstdlib>
#include <string>

#include "framework/autograd/grad_mode.h"
#include "framework/autograd/node.h"
#include "framework/ops/arith.h"
#include "framework/ops/shape.h"

namespace hf {

// --- backend ----------------------------------------------------------------------------------------

namespace {

ConvBackend backend_from_env() {
  const char* v = std::getenv("HEADFORGE_CONV");
  if (v == nullptr || *v == '\0') return ConvBackend::onednn;
  const std::string s(v);
  if (s == "reference") return ConvBackend::reference;
  if (s == "onednn") return ConvBackend::onednn;
  HF_FAIL("HEADFORGE_CONV must be 'reference' or 'onednn', got '", s, "'");
}

std::atomic<int> g_backend{-1};  // -1: HEADFORGE_CONV not read yet

// The kernels for `dtype` under conv_backend(): the one place the ops choose an implementation. oneDNN runs
// float32 only; float64 (gradient checks) always takes the reference.
const ConvKernels& active_kernels(DType dtype) {
  if (dtype == DType::f32 && conv_backend() == ConvBackend::onednn) return conv_onednn_kernels();
  return conv_reference_kernels();
}

}  // namespace

ConvBackend conv_backend() {
  int b = g_backend.load();
  if (b < 0) {
    int unset = -1;
    g_backend.compare_exchange_strong(unset, static_cast<int>(backend_from_env()));
    b = g_backend.load();
  }
  return static_cast<ConvBackend>(b);
}

void set_conv_backend(ConvBackend b) { g_backend.store(static_cast<int>(b)); }

Conv2dGeometry conv_geometry(int64_t stride, int64_t padding, int64_t dilation, int64_t groups) {
  return Conv2dGeometry{stride, stride, padding, padding, dilation, dilation, groups};
}

// --- checks -----------------------------------------------------------------------------------------

namespace {

void check_geometry(const char* op, const Conv2dGeometry& g) {
  HF_CHECK(g.stride_h >= 1 && g.stride_w >= 1, op, ": stride must be >= 1, got ", g.stride_h, "x", g.stride_w);
  HF_CHECK(g.pad_h >= 0 && g.pad_w >= 0, op, ": padding must be >= 0, got ", g.pad_h, "x", g.pad_w);
  HF_CHECK(g.dilation_h >= 1 && g.dilation_w >= 1, op, ": dilation must be >= 1, got ", g.dilation_h, "x",
           g.dilation_w);
  HF_CHECK(g.groups >= 1, op, ": groups must be >= 1, got ", g.groups);
}

void check_dtypes(const char* op, const Tensor& a, const Tensor& b) {
  HF_CHECK(a.defined() && b.defined(), op, ": undefined operand");
  HF_CHECK(a.dtype() == b.dtype(), op, ": dtype mismatch between ", a.describe(), " and ", b.describe());
  HF_CHECK(a.dtype() == DType::f32 || a.dtype() == DType::f64, op, ": expected float32 or float64, got ",
           a.describe());
}

// A convolution of an input of shape x with a weight of shape w (described as xd and wd in messages) under g;
// returns the output shape [N, Cout, Ho, Wo].
Shape check_conv(const char* op, const Shape& x, const std::string& xd, const Shape& w, const std::string& wd,
                 const Conv2dGeometry& g) {
  check_geometry(op, g);
  HF_CHECK(x.size() == 4, op, ": input must be 4-D [N, C, H, W], got ", xd);
  HF_CHECK(w.size() == 4, op, ": weight must be 4-D [Cout, Cin/groups, kh, kw], got ", wd);
  HF_CHECK(x[1] % g.groups == 0, op, ": input channels of ", xd, " not divisible by groups (", g.groups, ")");
  HF_CHECK(w[0] % g.groups == 0, op, ": output channels of weight ", wd, " not divisible by groups (",
           g.groups, ")");
  HF_CHECK(w[1] * g.groups == x[1], op, ": weight ", wd, " expects ", w[1] * g.groups,
           " input channels (", w[1], " per group x ", g.groups, " groups), input ", xd, " has ", x[1]);
  HF_CHECK(w[2] >= 1 && w[3] >= 1, op, ": empty kernel in weight ", wd);
  const int64_t ho = conv_out_size(x[2], w[2], g.stride_h, g.pad_h, g.dilation_h);
  const int64_t wo = conv_out_size(x[3], w[3], g.stride_w, g.pad_w, g.dilation_w);
  HF_CHECK(x[2] + 2 * g.pad_h >= g.dilation_h * (w[2] - 1) + 1 && x[3] + 2 * g.pad_w >= g.dilation_w * (w[3] - 1) + 1,
           op, ": kernel ", w[2], "x", w[3], " (dilation ", g.dilation_h, "x", g.dilation_w,
           ") is larger than the padded input ", xd, " (padding ", g.pad_h, "x", g.pad_w, ")");
  return {x[0], w[0], ho, wo};
}

// A bias for an output of `c` channels of `dtype` (`out` describes the output in messages).
void check_bias(const char* op, int64_t c, DType dtype, const std::string& out, const Tensor& bias) {
  HF_CHECK(bias.dim() == 1 && bias.size(0) == c, op, ": bias must be [", c, "], got ", bias.describe());
  HF_CHECK(bias.dtype() == dtype, op, ": dtype mismatch between bias ", bias.describe(), " and output ", out);
}

Tensor add_bias(const char* op, const Tensor& y, const Tensor& bias) {
  if (!bias.defined()) return y;
  check_bias(op, y.size(1), y.dtype(), y.describe(), bias);
  return y + reshape(bias, {1, y.size(1), 1, 1});
}

}  // namespace

// --- primitives -------------------------------------------------------------------------------------

Tensor conv2d_nobias(const Tensor& x, const Tensor& weight, const Conv2dGeometry& g) {
  check_dtypes("conv2d", x, weight);
  check_conv("conv2d", x.shape(), x.describe(), weight.shape(), weight.describe(), g);
  Tensor y = active_kernels(x.dtype()).forward(x, weight, g);
  const Shape xs = x.shape(), ws = weight.shape();
  return record("conv2d", {x, weight}, y, {x, weight}, [g, xs, ws](const BackwardContext& c) {
    Tensor gx, gw;
    if (c.needs_input_grad(0)) gx = conv2d_input_grad(c.grad(), c.saved(1), xs, g);
    if (c.needs_input_grad(1)) gw = conv2d_weight_grad(c.saved(0), c.grad(), ws, g);
    return Tensors{gx, gw};
  });
}

// gx = A_w^T gy, linear in gy and in w. For an incoming gradient u (shaped like x): <A_w^T gy, u> = <gy, A_w u>,
// so d/dgy = conv2d(u, w), and = <w, conv2d_weight_grad(u, gy)>, so d/dw = conv2d_weight_grad(u, gy).
Tensor conv2d_input_grad(const Tensor& gy, const Tensor& weight, const Shape& input_shape,
                         const Conv2dGeometry& g) {
  check_dtypes("conv2d_input_grad", gy, weight);
  const Shape ys = check_conv("conv2d_input_grad", input_shape, shape_str(input_shape), weight.shape(),
                              weight.describe(), g);
  HF_CHECK(gy.shape() == ys, "conv2d_input_grad: output gradient ", gy.describe(), " does not match the output ",
           shape_str(ys), " of input ", shape_str(input_shape), " and weight ", weight.describe());
  Tensor gx = active_kernels(gy.dtype()).backward_input(gy, weight, input_shape, g);
  const Shape ws = weight.shape();
  return record("conv2d_input_grad", {gy, weight}, gx, {gy, weight}, [g, ws](const BackwardContext& c) {
    Tensor ggy, gw;
    if (c.needs_input_grad(0)) ggy = conv2d_nobias(c.grad(), c.saved(1), g);
    if (c.needs_input_grad(1)) gw = conv2d_weight_grad(c.grad(), c.saved(0), ws, g);
    return Tensors{ggy, gw};
  });
}

// gw = B_x^T gy, linear in x and in gy. For an incoming gradient u (shaped like w): <gw, u> = <conv2d(x, u), gy>,
// so d/dx = conv2d_input_grad(gy, u) and d/dgy = conv2d(x, u).
Tensor conv2d_weight_grad(const Tensor& x, const Tensor& gy, const Shape& weight_shape, const Conv2dGeometry& g) {
  check_dtypes("conv2d_weight_grad", x, gy);
  const Shape ys = check_conv("conv2d_weight_grad", x.shape(), x.describe(), weight_shape, shape_str(weight_shape), g);
  HF_CHECK(gy.shape() == ys, "conv2d_weight_grad: output gradient ", gy.describe(), " does not match the output ",
           shape_str(ys), " of input ", x.describe(), " and weight ", shape_str(weight_shape));
  Tensor gw = active_kernels(x.dtype()).backward_weight(x, gy, weight_shape, g);
  const Shape xs = x.shape();
  return record("conv2d_weight_grad", {x, gy}, gw, {x, gy}, [g, xs](const BackwardContext& c) {
    Tensor gx, ggy;
    if (c.needs_input_grad(0)) gx = conv2d_input_grad(c.saved(1), c.grad(), xs, g);
    if (c.needs_input_grad(1)) ggy = conv2d_nobias(c.saved(0), c.grad(), g);
    return Tensors{gx, ggy};
  });
}

// --- conv2d, conv_transpose2d -----------------------------------------------------------------------

namespace {

// Inference (no graph): the bias and the activation in the kernel's own pass, one activation less alive.
Tensor conv2d_inference(const Tensor& x, const Tensor& weight, const Tensor& bias, const ConvActivation& act,
                        const Conv2dGeometry& g) {
  const char* op = "conv2d";
  check_dtypes(op, x, weight);
  const Shape ys = check_conv(op, x.shape(), x.describe(), weight.shape(), weight.describe(), g);
  if (bias.defined()) check_bias(op, ys[1], x.dtype(), shape_str(ys), bias);
  if (act.kind == ConvActivation::Kind::prelu)
    HF_CHECK(act.slopes.defined() && act.slopes.dim() == 1 &&
                 (act.slopes.size(0) == 1 || act.slopes.size(0) == ys[1]) && act.slopes.dtype() == x.dtype(),
             op, ": prelu slopes must be [1] or [", ys[1], "] of the input's dtype, got ",
             act.slopes.defined() ? act.slopes.describe() : std::string("none"));
  return active_kernels(x.dtype()).forward_inference(x, weight, bias, act, g);
}

}  // namespace

Tensor conv2d(const Tensor& x, const Tensor& weight, const Tensor& bias, const Conv2dGeometry& g) {
  if (!GradMode::enabled()) return conv2d_inference(x, weight, bias, {}, g);
  return add_bias("conv2d", conv2d_nobias(x, weight, g), bias);
}

Tensor conv2d(const Tensor& x, const Tensor& weight, const Tensor& bias, const Conv2dGeometry& g,
              const ConvActivation& act) {
  if (!GradMode::enabled()) return conv2d_inference(x, weight, bias, act, g);
  return conv_epilogue(conv2d(x, weight, bias, g), Tensor(), act);  // the recorded ops, the bias already added
}

Tensor conv_transpose2d(const Tensor& x, const Tensor& weight, const Tensor& bias, const Conv2dGeometry& g,
                        int64_t output_padding_h, int64_t output_padding_w) {
  const char* op = "conv_transpose2d";
  check_dtypes(op, x, weight);
  check_geometry(op, g);
  HF_CHECK(x.dim() == 4, op, ": input must be 4-D [N, C, H, W], got ", x.describe());
  HF_CHECK(weight.dim() == 4, op, ": weight must be 4-D [Cin, Cout/groups, kh, kw], got ", weight.describe());
  HF_CHECK(weight.size(0) == x.size(1), op, ": weight ", weight.describe(), " expects ", weight.size(0),
           " input channels, input ", x.describe(), " has ", x.size(1));
  HF_CHECK(x.size(1) % g.groups == 0, op, ": input channels of ", x.describe(), " not divisible by groups (",
           g.groups, ")");
  HF_CHECK(weight.size(2) >= 1 && weight.size(3) >= 1, op, ": empty kernel in weight ", weight.describe());
  HF_CHECK(output_padding_h >= 0 && output_padding_w >= 0 && output_padding_h < g.stride_h &&
               output_padding_w < g.stride_w,
           op, ": output_padding ", output_padding_h, "x", output_padding_w, " must be >= 0 and smaller than stride ",
           g.stride_h, "x", g.stride_w);
  const int64_t ho = (x.size(2) - 1) * g.stride_h - 2 * g.pad_h + g.dilation_h * (weight.size(2) - 1) +
                     output_padding_h + 1;
  const int64_t wo = (x.size(3) - 1) * g.stride_w - 2 * g.pad_w + g.dilation_w * (weight.size(3) - 1) +
                     output_padding_w + 1;
  HF_CHECK(ho >= 1 && wo >= 1, op, ": output size ", ho, "x", wo, " of input ", x.describe(), " and weight ",
           weight.describe(), " is empty (padding ", g.pad_h, "x", g.pad_w, " too large)");
  const Shape out_shape{x.size(0), weight.size(1) * g.groups, ho, wo};
  return add_bias(op, conv2d_input_grad(x, weight, out_shape, g), bias);
}

Tensor conv_transpose2d(const Tensor& x, const Tensor& weight, const Tensor& bias, int64_t stride, int64_t padding,
                        int64_t output_padding, int64_t groups, int64_t dilation) {
  return conv_transpose2d(x, weight, bias, conv_geometry(stride, padding, dilation, groups), output_padding,
                          output_padding);
}

}  // namespace hf
