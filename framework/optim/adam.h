// Adam with torch.optim.Adam's update exactly (L2 weight decay added to the gradient, bias correction).
#pragma once
#include "framework/optim/optimizer.h"

namespace hf {

struct AdamOptions {
  double lr = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0.0;  // L2: grad += weight_decay * param (Adam, not AdamW)

  // StyleGAN2's correction for a loss regularised every `interval` minibatches: with
  // r = interval / (interval + 1), lr * r and beta^r for both betas.
  AdamOptions lazy_regularization(int interval) const;
};

class Adam : public Optimizer {
 public:
  Adam(std::vector<Tensor> params, AdamOptions options = {});
  // Per parameter with a gradient: t += 1; g += wd * p; m = lerp(m, g, 1 - b1); v = b2 v + (1 - b2) g^2;
  // p -= lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps).
  void step() override;
  const AdamOptions& options() const { return options_; }

 protected:
  std::vector<std::string> slot_names() const override { return {"exp_avg", "exp_avg_sq"}; }

 private:
  AdamOptions options_;
};

}  // namespace hf
