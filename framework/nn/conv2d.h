// The 2-D convolution layer as a module (torch.nn.Conv2d: its default init and state-dict names), optionally
// spectrally normalised (torch.nn.utils.spectral_norm: parameter "weight_orig", buffers "weight_u" and "weight_v"),
// as SPADE's discriminator uses it.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "framework/core/rng.h"
#include "framework/nn/module.h"
#include "framework/nn/spectral_norm.h"
#include "framework/ops/conv_kernels.h"

namespace hf {

struct Conv2dOptions {
  int64_t stride = 1;
  int64_t padding = 0;
  bool bias = true;
  bool spectral_norm = false;  // weight_orig / sigma, one power iteration per training forward
};

class Conv2d : public Module {
 public:
  // weight [out, in, k, k] and bias [out] ~ U(-1/sqrt(in k k), 1/sqrt(in k k)) (torch's default).
  Conv2d(int64_t in_channels, int64_t out_channels, int64_t kernel, Conv2dOptions opt, Generator& gen,
         DType dtype = DType::f32);

  // x [N, in, H, W] -> [N, out, Ho, Wo].
  Tensor forward(const Tensor& x) const;
  Tensor operator()(const Tensor& x) const { return forward(x); }
  // act(forward(x)), fused into the convolution at inference.
  Tensor forward(const Tensor& x, const ConvActivation& act) const;
  // The weight the forward uses now (weight_orig / sigma under spectral norm, without updating u and v).
  Tensor effective_weight() const;
  std::string describe() const;  // "Conv2d(3 -> 64, k4 s2 p1, spectral)"

  int64_t in_channels, out_channels, kernel;
  Conv2dOptions options;
  Tensor weight;  // [out, in, k, k]: "weight", or "weight_orig" under spectral norm
  Tensor bias;    // [out], undefined without bias
  std::optional<SpectralNorm> sn;

 private:
  Conv2dGeometry geometry_;
};

}  // namespace hf
