#include "framework/optim/adam.h"

#include <cmath>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/core/threads.h"

namespace hf {

AdamOptions AdamOptions::lazy_regularization(int interval) const {
  HF_CHECK(interval >= 1, "AdamOptions::lazy_regularization: interval must be at least 1, got ", interval);
  const double r = static_cast<double>(interval) / (interval + 1);
  AdamOptions o = *this;
  o.lr = lr * r;
  o.beta1 = std::pow(beta1, r);
  o.beta2 = std::pow(beta2, r);
  return o;
}

Adam::Adam(std::vector<Tensor> params, AdamOptions o) : Optimizer(std::move(params), o.lr, "Adam"), options_(o) {
  HF_CHECK(o.eps >= 0.0, "Adam: invalid eps ", o.eps);
  HF_CHECK(o.beta1 >= 0.0 && o.beta1 < 1.0, "Adam: invalid beta1 ", o.beta1, " (must be in [0, 1))");
  HF_CHECK(o.beta2 >= 0.0 && o.beta2 < 1.0, "Adam: invalid beta2 ", o.beta2, " (must be in [0, 1))");
  HF_CHECK(o.weight_decay >= 0.0, "Adam: invalid weight_decay ", o.weight_decay);
}

void Adam::step() {
  NoGradGuard no_grad;
  const double b1 = options_.beta1, b2 = options_.beta2, wd = options_.weight_decay;
  for (size_t i = 0; i < params_.size(); ++i) {
    Tensor g = contiguous_grad(i);
    if (!g.defined()) continue;
    Tensor& p = params_[i];
    ParamState& s = param_state(i);
    if (!s.slots[0].defined()) {
      s.slots[0] = Tensor::zeros(p.shape(), p.dtype());
      s.slots[1] = Tensor::zeros(p.shape(), p.dtype());
    }
    s.step += 1;
    // Scalars in double, as torch computes them in Python before they reach the kernels.
    const double bias_correction1 = 1.0 - std::pow(b1, static_cast<double>(s.step));
    const double bias_correction2 = 1.0 - std::pow(b2, static_cast<double>(s.step));
    const double step_size = lr_ / bias_correction1;
    const double bc2_sqrt = std::sqrt(bias_correction2);
    dispatch_float(p.dtype(), "Adam::step", [&]<typename T>() {
      T* pp = p.data<T>();
      const T* gp = g.data<T>();
      T* m = s.slots[0].data<T>();
      T* v = s.slots[1].data<T>();
      const T w1 = static_cast<T>(1.0 - b1), tb2 = static_cast<T>(b2), w2 = static_cast<T>(1.0 - b2);
      const T twd = static_cast<T>(wd), tbc2 = static_cast<T>(bc2_sqrt), teps = static_cast<T>(options_.eps);
      const T neg_step = static_cast<T>(-step_size);
      const int64_t n = p.numel();
      constexpr int64_t kBlock = 1 << 14;
      parallel_for((n + kBlock - 1) / kBlock, [&](int64_t b) {
        const int64_t end = std::min(n, (b + 1) * kBlock);
        for (int64_t j = b * kBlock; j < end; ++j) {
          const T gj = wd != 0.0 ? gp[j] + twd * pp[j] : gp[j];
          // torch's lerp: start + w (end - start) for w < 0.5, else end - (end - start)(1 - w).
          m[j] = (1.0 - b1) < 0.5 ? m[j] + w1 * (gj - m[j]) : gj - (gj - m[j]) * (T(1) - w1);
          v[j] = v[j] * tb2 + w2 * gj * gj;
          const T denom = std::sqrt(v[j]) / tbc2 + teps;
          pp[j] = pp[j] + neg_step * (m[j] / denom);
        }
      }, n >= 2 * kBlock);
    });
    p.bump_version();
  }
}

}  // namespace hf
