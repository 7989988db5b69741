// StyleGAN2's synthesis layers (paper §3.2; stylegan2-ada-pytorch training/networks.py SynthesisLayer,
// ToRGBLayer): a modulated, demodulated 3x3 conv (optionally x2 upsampling) with per-layer noise of learned
// strength, bias and lrelu; and the 1x1 modulated, non-demodulated toRGB.
#pragma once
#include <cstdint>

#include "framework/core/rng.h"
#include "framework/nn/module.h"
#include "models/stylegan2/fully_connected.h"

namespace hf::stylegan2 {

// Per-layer noise: random N(0, 1) planes (training), the stored noise_const planes (inference, so a head is
// reproducible: stylegan2-ada's noise_mode='const'), or none.
enum class NoiseMode { random, constant, none };
struct Noise {
  NoiseMode mode = NoiseMode::random;
  Generator* gen = nullptr;  // required for random
};

class SynthesisLayer : public Module {
 public:
  SynthesisLayer(int64_t in_channels, int64_t out_channels, int64_t w_dim, int64_t resolution, int64_t up,
                 Generator& gen, DType dtype = DType::f32);
  // x [N, in, R/up, R/up], w [N, w_dim] -> [N, out, R, R].
  Tensor forward(const Tensor& x, const Tensor& w, const Noise& noise, double gain = 1.0) const;

  int64_t in_channels, out_channels, resolution, up;
  std::shared_ptr<FullyConnectedLayer> affine;  // w -> styles, bias initialised to 1
  Tensor weight, bias, noise_strength;          // [out, in, 3, 3], [out], [1]
  Tensor noise_const, resample_filter;          // buffers [R, R], [4, 4]
};

class ToRGBLayer : public Module {
 public:
  ToRGBLayer(int64_t in_channels, int64_t out_channels, int64_t w_dim, Generator& gen, DType dtype = DType::f32);
  // x [N, in, R, R], w [N, w_dim] -> [N, out, R, R]: styles x 1/sqrt(in), no demodulation, bias, linear.
  Tensor forward(const Tensor& x, const Tensor& w) const;

  int64_t in_channels, out_channels;
  double weight_gain;
  std::shared_ptr<FullyConnectedLayer> affine;
  Tensor weight, bias;  // [out, in, 1, 1], [out]
};

}  // namespace hf::stylegan2
