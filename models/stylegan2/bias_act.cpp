// bias_act and normalize_2nd_moment (paper §3.2; stylegan2-ada-pytorch torch_utils/ops/bias_act.py, _bias_act_ref).
#include "models/stylegan2/bias_act.h"

#include <cmath>

#include "framework/core/error.h"
#include "framework/ops/ops.h"

namespace hf::stylegan2 {

double default_gain(Activation act) { return act == Activation::lrelu ? std::sqrt(2.0) : 1.0; }

Tensor bias_act(const Tensor& x, const Tensor& b, Activation act, double gain, std::optional<double> clamp) {
  HF_CHECK(x.defined() && x.dim() >= 2, "bias_act: input ", x.describe(), " should have a channel axis 1");
  Tensor y = x;
  if (b.defined()) {
    HF_CHECK(b.dim() == 1 && b.size(0) == x.size(1), "bias_act: bias ", b.describe(), " does not match the ",
             x.size(1), " channels of ", x.describe());
    Shape s(static_cast<size_t>(x.dim()), 1);
    s[1] = b.size(0);
    const Tensor bb = b.dtype() == x.dtype() ? b : to_dtype(b, x.dtype());
    y = y + reshape(bb, s);
  }
  if (act == Activation::lrelu) y = leaky_relu(y, 0.2);
  const double g = default_gain(act) * gain;
  if (g != 1.0) y = y * g;
  if (clamp) y = hf::clamp(y, -*clamp, *clamp);
  return y;
}

Tensor normalize_2nd_moment(const Tensor& x, double eps) {
  return x * rsqrt(mean(square(x), {1}, true) + eps);
}

}  // namespace hf::stylegan2
