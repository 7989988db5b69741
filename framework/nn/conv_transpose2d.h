// The transposed 2-D convolution layer as a module (torch.nn.ConvTranspose2d: its default init and state-dict
// names), the up-sampling of pix2pix's U-Net decoder.
#pragma once
#include <cstdint>
#include <string>

#include "framework/core/rng.h"
#include "framework/nn/module.h"

namespace hf {

class ConvTranspose2d : public Module {
 public:
  // weight [in, out, k, k] and bias [out] ~ U(-b, b), b = 1/sqrt(out k k) (torch's default: its fan_in is size(1)).
  ConvTranspose2d(int64_t in_channels, int64_t out_channels, int64_t kernel, int64_t stride, int64_t padding,
                  bool bias, Generator& gen, DType dtype = DType::f32);

  // x [N, in, H, W] -> [N, out, (H - 1) stride - 2 padding + k, ...].
  Tensor forward(const Tensor& x) const;
  Tensor operator()(const Tensor& x) const { return forward(x); }
  std::string describe() const;

  int64_t in_channels, out_channels, kernel, stride, padding;
  Tensor weight;  // [in, out, k, k]
  Tensor bias;    // [out], undefined without bias
};

}  // namespace hf
