// torch.nn.BatchNorm2d as a module (pix2pix's default `batch` norm): affine weight and bias, running statistics
// and num_batches_tracked as buffers (torch's state-dict names), batch statistics while training, the running
// ones in eval mode.
#pragma once
#include <cstdint>

#include "framework/nn/module.h"

namespace hf {

class BatchNorm2d : public Module {
 public:
  // weight 1, bias 0, running_mean 0, running_var 1 (torch's reset_parameters).
  explicit BatchNorm2d(int64_t channels, double eps = 1e-5, double momentum = 0.1, DType dtype = DType::f32);
  // x [N, channels, H, W] -> same shape; training updates the running statistics in place.
  Tensor forward(const Tensor& x) const;
  Tensor operator()(const Tensor& x) const { return forward(x); }

  int64_t channels;
  double eps, momentum;
  Tensor weight, bias, running_mean, running_var, num_batches_tracked;
};

}  // namespace hf
