// StyleGAN2's equalised-lr convolution layer (paper §3.2, its discriminators; spec §3.4; stylegan2-ada-pytorch
// training/networks.py Conv2dLayer): N(0, 1) weights scaled by 1/sqrt(fan_in) at run time, optional FIR x2
// down-sampling, bias and activation with gain.
#pragma once
#include <cstdint>
#include <optional>

#include "framework/core/rng.h"
#include "framework/nn/module.h"
#include "models/stylegan2/bias_act.h"

namespace hf::stylegan2 {

class Conv2dLayer : public Module {
 public:
  Conv2dLayer(int64_t in_channels, int64_t out_channels, int64_t kernel, Activation act, Generator& gen,
              bool bias = true, int64_t down = 1, DType dtype = DType::f32);
  // x [N, in, H, W] -> [N, out, H/down, W/down]; gain multiplies the activation's gain.
  Tensor forward(const Tensor& x, double gain = 1.0) const;

  int64_t in_channels, out_channels, kernel, down;
  Activation act;
  double weight_gain;
  Tensor weight, bias;   // [out, in, k, k], [out] (undefined without bias)
  Tensor resample_filter;
};

}  // namespace hf::stylegan2
