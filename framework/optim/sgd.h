// SGD with torch.optim.SGD's update exactly (momentum, dampening, Nesterov, L2 weight decay).
#pragma once
#include "framework/optim/optimizer.h"

namespace hf {

struct SGDOptions {
  double lr = 1e-2;
  double momentum = 0.0;
  double dampening = 0.0;
  double weight_decay = 0.0;
  bool nesterov = false;  // needs momentum > 0 and dampening == 0
};

class SGD : public Optimizer {
 public:
  SGD(std::vector<Tensor> params, SGDOptions options = {});
  // g += wd * p; with momentum: buf = g on the first step, else buf = momentum buf + (1 - dampening) g;
  // g = nesterov ? g + momentum buf : buf. Then p -= lr g.
  void step() override;
  const SGDOptions& options() const { return options_; }

 protected:
  std::vector<std::string> slot_names() const override { return {"momentum_buffer"}; }

 private:
  SGDOptions options_;
};

}  // namespace hf
