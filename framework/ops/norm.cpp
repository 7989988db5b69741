#include "framework/ops/norm.h"

#include <vector>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/ops/arith.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/reduce.h"
#include "framework/ops/shape.h"

namespace hf {

namespace {

void check_channel_tensor(const Tensor& p, const char* what, const Tensor& x, const char* op) {
  if (!p.defined()) return;
  HF_CHECK(p.dim() == 1 && p.size(0) == x.size(1), op, ": ", what, " ", p.describe(), " does not match the ",
           x.size(1), " channels of input ", x.describe(), " (expected [", x.size(1), "])");
  HF_CHECK(p.dtype() == x.dtype(), op, ": ", what, " ", p.describe(), " has another dtype than input ", x.describe());
}

void check_inputs(const char* op, const Tensor& x, const Tensor& rm, const Tensor& rv, const Tensor& w,
                  const Tensor& b, int64_t min_dim, const char* layout) {
  HF_CHECK(x.defined(), op, ": undefined input");
  HF_CHECK(is_floating(x.dtype()), op, ": input ", x.describe(), " is not floating point");
  HF_CHECK(x.dim() >= min_dim, op, ": input ", x.describe(), " is not ", layout);
  HF_CHECK(rm.defined() == rv.defined(), op, ": running_mean and running_var must be given together (got ",
           rm.defined() ? rm.describe() : "none", " and ", rv.defined() ? rv.describe() : "none", ")");
  check_channel_tensor(rm, "running_mean", x, op);
  check_channel_tensor(rv, "running_var", x, op);
  check_channel_tensor(w, "weight", x, op);
  check_channel_tensor(b, "bias", x, op);
}

// A [C] tensor viewed as [1, C, 1, ...] so it broadcasts against an ndim-d input.
Tensor channel_view(const Tensor& p, int64_t ndim) {
  Shape s(static_cast<size_t>(ndim), 1);
  s[1] = p.size(0);
  return reshape(p, s);
}

std::vector<int64_t> axes_from(int64_t first, int64_t ndim, bool skip_channel) {
  std::vector<int64_t> axes;
  for (int64_t a = first; a < ndim; ++a)
    if (!(skip_channel && a == 1)) axes.push_back(a);
  return axes;
}

// Mean over `axes` (kept). With the batch axis among them, the trailing axes go first and the batch axis last:
// for a contiguous [N, C, H, W] input the big reduction then reads memory in order instead of transposing a copy.
Tensor mean_keep(const Tensor& t, const std::vector<int64_t>& axes) {
  if (axes.size() > 1 && axes.front() == 0) {
    return mean(mean(t, std::vector<int64_t>(axes.begin() + 1, axes.end()), /*keepdim=*/true), {0}, /*keepdim=*/true);
  }
  return mean(t, axes, /*keepdim=*/true);
}

// (x - mean) * rsqrt(var + eps) * weight + bias, the variance biased, over `axes` (kept); the weight is folded
// into the small per-group scale so the full-size work is one subtraction, one multiply and the optional add.
Tensor normalize_with_batch_stats(const Tensor& x, const std::vector<int64_t>& axes, const Tensor& w, const Tensor& b,
                                  double eps, Tensor& mean_out, Tensor& var_out) {
  mean_out = mean_keep(x, axes);
  Tensor d = sub(x, mean_out);
  var_out = mean_keep(square(d), axes);
  Tensor scale = rsqrt(add(var_out, eps));
  if (w.defined()) scale = mul(scale, channel_view(w, x.dim()));
  Tensor y = mul(d, scale);
  return b.defined() ? add(y, channel_view(b, x.dim())) : y;
}

// Normalisation with given [C] statistics: x * scale + shift, scale = weight * rsqrt(var + eps) and
// shift = bias - mean * scale computed on [C] first (two full-size passes).
Tensor normalize_with_running_stats(const Tensor& x, const Tensor& rm, const Tensor& rv, const Tensor& w,
                                    const Tensor& b, double eps) {
  const int64_t nd = x.dim();
  Tensor scale = rsqrt(add(rv, eps));
  if (w.defined()) scale = mul(scale, w);
  Tensor shift = neg(mul(rm, scale));
  if (b.defined()) shift = add(shift, b);
  return add(mul(x, channel_view(scale, nd)), channel_view(shift, nd));
}

// running = (1 - momentum) * running + momentum * stat, in place and unrecorded (stat: [C] values).
void update_running(const Tensor& running, const Tensor& stat, double momentum) {
  NoGradGuard no_grad;
  Tensor r = running;
  r.mul_(1.0 - momentum);
  r.add_(reshape(stat.detach(), {running.size(0)}), momentum);
}

}  // namespace

Tensor batch_norm(const Tensor& x, const Tensor& running_mean, const Tensor& running_var, const Tensor& weight,
                  const Tensor& bias, bool training, double momentum, double eps) {
  check_inputs("batch_norm", x, running_mean, running_var, weight, bias, 2, "[N, C, ...]");
  if (!training) {
    HF_CHECK(running_mean.defined(), "batch_norm: evaluation mode needs running_mean and running_var (input ",
             x.describe(), ")");
    return normalize_with_running_stats(x, running_mean, running_var, weight, bias, eps);
  }
  const int64_t count = x.size(1) == 0 ? 0 : x.numel() / x.size(1);
  HF_CHECK(count > 1, "batch_norm: training needs more than 1 value per channel, got input ", x.describe());
  Tensor mu, var;
  Tensor y = normalize_with_batch_stats(x, axes_from(0, x.dim(), true), weight, bias, eps, mu, var);
  if (running_mean.defined()) {
    update_running(running_mean, mu, momentum);
    NoGradGuard no_grad;
    update_running(running_var, mul(var.detach(), static_cast<double>(count) / static_cast<double>(count - 1)),
                   momentum);
  }
  return y;
}

Tensor instance_norm(const Tensor& x, const Tensor& running_mean, const Tensor& running_var, const Tensor& weight,
                     const Tensor& bias, bool use_input_stats, double momentum, double eps) {
  check_inputs("instance_norm", x, running_mean, running_var, weight, bias, 3, "[N, C, spatial...]");
  if (!use_input_stats) {
    HF_CHECK(running_mean.defined(), "instance_norm: use_input_stats=false needs running_mean and running_var (input ",
             x.describe(), ")");
    return normalize_with_running_stats(x, running_mean, running_var, weight, bias, eps);
  }
  const int64_t count = x.numel() == 0 ? 0 : x.numel() / (x.size(0) * x.size(1));
  HF_CHECK(count > 1, "instance_norm: needs more than 1 spatial element per channel, got input ", x.describe());
  Tensor mu, var;
  Tensor y = normalize_with_batch_stats(x, axes_from(2, x.dim(), false), weight, bias, eps, mu, var);
  if (running_mean.defined()) {
    NoGradGuard no_grad;
    // The batch mean of the per-instance statistics, as torch (which runs batch_norm on [1, N*C, ...]).
    std::vector<int64_t> stat_axes = axes_from(0, x.dim(), true);
    update_running(running_mean, mean(mu.detach(), stat_axes), momentum);
    Tensor unbiased = mul(var.detach(), static_cast<double>(count) / static_cast<double>(count - 1));
    update_running(running_var, mean(unbiased, stat_axes), momentum);
  }
  return y;
}

}  // namespace hf
