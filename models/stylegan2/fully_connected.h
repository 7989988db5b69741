// StyleGAN2's FullyConnectedLayer (paper §3.2; stylegan2-ada-pytorch training/networks.py): the equalised-lr
// linear layer of framework/nn with its activation, the building block of the mapping networks and D's epilogue.
#pragma once
#include "framework/nn/linear.h"
#include "models/stylegan2/bias_act.h"

namespace hf::stylegan2 {

class FullyConnectedLayer : public EqualizedLinear {
 public:
  FullyConnectedLayer(int64_t in, int64_t out, Activation act, Generator& gen, EqualizedLinearOptions opt = {},
                      DType dtype = DType::f32)
      : EqualizedLinear(in, out, gen, opt, dtype), act(act) {}
  // act(x W^T * weight_gain + b * bias_gain) * default_gain(act).
  Tensor forward(const Tensor& x) const { return bias_act(EqualizedLinear::forward(x), Tensor(), act); }
  Tensor operator()(const Tensor& x) const { return forward(x); }

  Activation act;
};

}  // namespace hf::stylegan2
