// StyleGAN2's synthesis network, "skip" architecture (paper §3.2; spec §3.3; stylegan2-ada-pytorch
// training/networks.py SynthesisBlock, SynthesisNetwork): a learned 4x4 constant, then per resolution conv0 (x2 up)
// and conv1, and img = upsample(img) + toRGB(x) at every block. Blocks are named b4, b8, ... as there.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "framework/nn/module.h"
#include "models/stylegan2/synthesis_layer.h"

namespace hf::stylegan2 {

// min(channel_base / res, channel_max): the width at resolution res.
int64_t channels_at(int64_t res, int64_t channel_base, int64_t channel_max);

class SynthesisBlock : public Module {
 public:
  // in_channels 0: the first (4x4) block, with `const` and conv1 only.
  SynthesisBlock(int64_t in_channels, int64_t out_channels, int64_t w_dim, int64_t resolution, int64_t img_channels,
                 Generator& gen, DType dtype = DType::f32);
  // ws [N, num_conv + num_torgb, w_dim]; x and img undefined for the first block. Returns {x, img}.
  std::pair<Tensor, Tensor> forward(const Tensor& x, const Tensor& img, const Tensor& ws, const Noise& noise) const;

  int64_t in_channels, out_channels, resolution, num_conv, num_torgb = 1;
  Tensor constant;  // [out, 4, 4] (first block)
  std::shared_ptr<SynthesisLayer> conv0, conv1;
  std::shared_ptr<ToRGBLayer> torgb;
  Tensor resample_filter;
};

class SynthesisNetwork : public Module {
 public:
  SynthesisNetwork(int64_t w_dim, int64_t img_resolution, int64_t img_channels, int64_t channel_base,
                   int64_t channel_max, Generator& gen, DType dtype = DType::f32);
  // ws [N, num_ws, w_dim] -> img [N, img_channels, R, R] (no output activation).
  Tensor forward(const Tensor& ws, const Noise& noise) const;

  int64_t w_dim, img_resolution, img_channels, num_ws = 0;
  std::vector<std::shared_ptr<SynthesisBlock>> blocks;
};

}  // namespace hf::stylegan2
