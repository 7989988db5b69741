#include "framework/optim/sgd.h"

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/core/threads.h"

namespace hf {

SGD::SGD(std::vector<Tensor> params, SGDOptions o) : Optimizer(std::move(params), o.lr, "SGD"), options_(o) {
  HF_CHECK(o.momentum >= 0.0, "SGD: invalid momentum ", o.momentum);
  HF_CHECK(o.weight_decay >= 0.0, "SGD: invalid weight_decay ", o.weight_decay);
  HF_CHECK(!o.nesterov || (o.momentum > 0.0 && o.dampening == 0.0),
           "SGD: Nesterov momentum requires a momentum and zero dampening, got momentum ", o.momentum,
           " and dampening ", o.dampening);
}

void SGD::step() {
  NoGradGuard no_grad;
  const SGDOptions& o = options_;
  for (size_t i = 0; i < params_.size(); ++i) {
    Tensor g = contiguous_grad(i);
    if (!g.defined()) continue;
    Tensor& p = params_[i];
    ParamState& s = param_state(i);
    s.step += 1;
    // torch clones the (decayed) gradient into a fresh buffer on the first momentum step.
    const bool first = o.momentum != 0.0 && !s.slots[0].defined();
    if (first) s.slots[0] = Tensor::empty(p.shape(), p.dtype());
    dispatch_float(p.dtype(), "SGD::step", [&]<typename T>() {
      T* pp = p.data<T>();
      const T* gp = g.data<T>();
      T* buf = o.momentum != 0.0 ? s.slots[0].data<T>() : nullptr;
      const T wd = static_cast<T>(o.weight_decay), mom = static_cast<T>(o.momentum);
      const T keep = static_cast<T>(1.0 - o.dampening), neg_lr = static_cast<T>(-lr_);
      const int64_t n = p.numel();
      constexpr int64_t kBlock = 1 << 14;
      parallel_for((n + kBlock - 1) / kBlock, [&](int64_t b) {
        const int64_t end = std::min(n, (b + 1) * kBlock);
        for (int64_t j = b * kBlock; j < end; ++j) {
          T gj = o.weight_decay != 0.0 ? gp[j] + wd * pp[j] : gp[j];
          if (buf) {
            buf[j] = first ? gj : buf[j] * mom + keep * gj;
            gj = o.nesterov ? gj + mom * buf[j] : buf[j];
          }
          pp[j] = pp[j] + neg_lr * gj;
        }
      }, n >= 2 * kBlock);
    });
    p.bump_version();
  }
}

}  // namespace hf
