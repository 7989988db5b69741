// torch.nn.InstanceNorm2d as a module, affine = False and no running statistics (pix2pix's `instance` norm and
// SPADE's `spectralinstance` layers): each (sample, channel) plane normalised over its pixels. No state.
#pragma once
#include <cstdint>
#include <string>

#include "framework/nn/module.h"

namespace hf {

class InstanceNorm2d : public Module {
 public:
  explicit InstanceNorm2d(int64_t channels, double eps = 1e-5);
  // x [N, channels, H, W] (H W > 1) -> same shape.
  Tensor forward(const Tensor& x) const;
  Tensor operator()(const Tensor& x) const { return forward(x); }

  int64_t channels;
  double eps;
};

}  // namespace hf
