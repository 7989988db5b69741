// bias_act and normalize_2nd_moment (paper §3.2; stylegan2-ada-pytorch torch_utils/ops/bias_act.py).
#include "models/stylegan2/bias_act.h"

#include <cmath>

#include "framework/autograd/node.h"
#include "framework/core/error.h"
#include "framework/ops/kernels.h"
#include "framework/ops/ops.h"

namespace hf::stylegan2 {

namespace {

constexpr double kSlope = 0.2;

// The gradient of act(x + b) * g given the output y: gy * g where y > 0 (or act is linear), gy * g * slope
// elsewhere, as bias_act.py's fused backward (lrelu's mask read from y, the same sign as x + b since g > 0). It is
// linear in gy with a mask that is constant almost everywhere, so its own gradient is the same map of the
// incoming gradient and nothing flows into y.
Tensor bias_act_grad(const Tensor& gy, const Tensor& y, Activation act, double g) {
  Tensor gx;
  if (act == Activation::linear) {
    gx = g == 1.0 ? gy : gy * g;
    return gx;
  }
  HF_CHECK(gy.shape() == y.shape() && gy.dtype() == y.dtype(), "bias_act: gradient ", gy.describe(),
           " does not match the output ", y.describe());
  gx = dispatch_float(gy.dtype(), "bias_act", [&]<typename T>() {
    const T tg = static_cast<T>(g), ts = static_cast<T>(kSlope);
    return kernels::map2<T>(gy, y, gy.shape(), [tg, ts](T a, T v) {
      const T ga = a * tg;
      return v > 0 ? ga : ga * ts;
    });
  });
  const Tensor mask = y;
  return record("bias_act_grad", {gy}, gx, {}, [mask, act, g](const BackwardContext& c) {
    return Tensors{bias_act_grad(c.grad(), mask, act, g)};
  });
}

}  // namespace

double default_gain(Activation act) { return act == Activation::lrelu ? std::sqrt(2.0) : 1.0; }

// One pass over x instead of three (add, leaky_relu, scale) forward and backward: elementwise passes over the
// 64^2 activations are most of what is not convolution in a StyleGAN2 step (issue 16).
Tensor bias_act(const Tensor& x, const Tensor& b, Activation act, double gain, std::optional<double> clamp) {
  HF_CHECK(x.defined() && x.dim() >= 2, "bias_act: input ", x.describe(), " should have a channel axis 1");
  HF_CHECK(is_floating(x.dtype()), "bias_act: expected a floating-point input, got ", x.describe());
  const double g = default_gain(act) * gain;
  HF_CHECK(g > 0, "bias_act: the gain ", g, " should be positive");
  Tensor bb;
  if (b.defined()) {
    HF_CHECK(b.dim() == 1 && b.size(0) == x.size(1), "bias_act: bias ", b.describe(), " does not match the ",
             x.size(1), " channels of ", x.describe());
    Shape s(static_cast<size_t>(x.dim()), 1);
    s[1] = b.size(0);
    bb = reshape(b.dtype() == x.dtype() ? b : to_dtype(b, x.dtype()), s);
  }
  if (!bb.defined() && act == Activation::linear && g == 1.0 && !clamp) return x;
  const bool lrelu = act == Activation::lrelu;
  // The same float operations in the same order as add, leaky_relu and the scalar product one after the other.
  Tensor y = dispatch_float(x.dtype(), "bias_act", [&]<typename T>() {
    const T tg = static_cast<T>(g), ts = static_cast<T>(kSlope);
    auto f = [tg, ts, lrelu, g](T v) {
      if (lrelu) v = v > 0 ? v : ts * v;
      return g != 1.0 ? v * tg : v;
    };
    if (!bb.defined()) return kernels::map1<T>(x, f);
    return kernels::map2<T>(x, bb, x.shape(), [f](T v, T c) { return f(v + c); });
  });
  const Shape bias_shape = bb.defined() ? bb.shape() : Shape{};
  const Tensors inputs = bb.defined() ? Tensors{x, bb} : Tensors{x};
  y = record("bias_act", inputs, y, {y}, [act, g, bias_shape](const BackwardContext& c) {
    const Tensor gx = bias_act_grad(c.grad(), c.saved(0).detach(), act, g);
    Tensors out{c.needs_input_grad(0) ? gx : Tensor()};
    if (!bias_shape.empty()) out.push_back(c.needs_input_grad(1) ? sum_to(gx, bias_shape) : Tensor());
    return out;
  });
  if (clamp) y = hf::clamp(y, -*clamp, *clamp);
  return y;
}

Tensor normalize_2nd_moment(const Tensor& x, double eps) {
  return x * rsqrt(mean(square(x), {1}, true) + eps);
}

}  // namespace hf::stylegan2
