// Fully connected layers: Linear (torch.nn.Linear, with its default init) and EqualizedLinear
// (StyleGAN2's FullyConnectedLayer: N(0,1) weights scaled at run time, the equalized learning rate).
#pragma once
#include <cstdint>
#include <string>

#include "framework/core/rng.h"
#include "framework/nn/module.h"

namespace hf {

class Linear : public Module {
 public:
  // weight [out, in] and bias [out] ~ U(-1/sqrt(in), 1/sqrt(in)) (torch's kaiming_uniform_(a=sqrt(5)) rule).
  Linear(int64_t in_features, int64_t out_features, bool bias, Generator& gen, DType dtype = DType::f32);
  Linear(int64_t in_features, int64_t out_features, Generator& gen, DType dtype = DType::f32)
      : Linear(in_features, out_features, true, gen, dtype) {}

  // x: [..., in] -> [..., out].
  Tensor forward(const Tensor& x) const;
  Tensor operator()(const Tensor& x) const { return forward(x); }
  std::string describe() const;  // "Linear(3 -> 4)"

  int64_t in_features, out_features;
  Tensor weight;  // [out, in]
  Tensor bias;    // [out], undefined without bias
};

struct EqualizedLinearOptions {
  bool bias = true;
  double lr_multiplier = 1.0;  // scales the effective learning rate of both weight and bias
  double bias_init = 0.0;      // initial (effective / lr_multiplier) bias value
};

class EqualizedLinear : public Module {
 public:
  // weight ~ N(0, 1) / lr_multiplier; bias = bias_init. The forward uses weight * lr_multiplier / sqrt(in)
  // and bias * lr_multiplier, so the effective initial layer is N(0, 1/in) weights and bias_init * lr_multiplier.
  EqualizedLinear(int64_t in_features, int64_t out_features, Generator& gen, EqualizedLinearOptions opt = {},
                  DType dtype = DType::f32);

  // x: [..., in] -> [..., out]; no activation (callers apply theirs). Parameters are cast to x's dtype.
  Tensor forward(const Tensor& x) const;
  Tensor operator()(const Tensor& x) const { return forward(x); }
  std::string describe() const;  // "EqualizedLinear(512 -> 512, lr_multiplier 0.01)"

  int64_t in_features, out_features;
  double weight_gain, bias_gain;
  Tensor weight;  // [out, in]
  Tensor bias;    // [out], undefined without bias
};

}  // namespace hf
