// StyleGAN2's "resnet" discriminator with projection conditioning (paper §3.2: D_M, D_H, D_MH, each conditioned on
// z_g; spec §3.4; stylegan2-ada-pytorch training/networks.py DiscriminatorBlock, DiscriminatorEpilogue,
// Discriminator): fromRGB at the first block, conv0, conv1 (down), a 1x1 skip (down, no bias), sum x sqrt(1/2);
// at 4x4 minibatch std, conv, FC, FC to cmap_dim; logit = <out, cmap> / sqrt(cmap_dim), cmap from D's own mapping
// of c. With c_dim 0 there is no mapping and the last FC has one output.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "framework/nn/module.h"
#include "models/stylegan2/conv2d_layer.h"
#include "models/stylegan2/fully_connected.h"
#include "models/stylegan2/mapping_network.h"

namespace hf::stylegan2 {

class DiscriminatorBlock : public Module {
 public:
  // in_channels 0: the first block, reading the image through fromrgb.
  DiscriminatorBlock(int64_t in_channels, int64_t tmp_channels, int64_t out_channels, int64_t resolution,
                     int64_t img_channels, Generator& gen, DType dtype = DType::f32);
  // x [N, in, R, R] (or the image [N, img_channels, R, R] for the first block) -> [N, out, R/2, R/2].
  Tensor forward(const Tensor& x) const;

  int64_t in_channels, tmp_channels, out_channels, resolution, img_channels;
  std::shared_ptr<Conv2dLayer> fromrgb, conv0, conv1, skip;
};

class DiscriminatorEpilogue : public Module {
 public:
  DiscriminatorEpilogue(int64_t in_channels, int64_t cmap_dim, int64_t mbstd_group_size, Generator& gen,
                        DType dtype = DType::f32);
  // x [N, C, 4, 4], cmap [N, cmap_dim] (undefined when cmap_dim 0) -> logits [N, 1].
  Tensor forward(const Tensor& x, const Tensor& cmap) const;

  int64_t in_channels, cmap_dim, mbstd_group_size;
  std::shared_ptr<Conv2dLayer> conv;
  std::shared_ptr<FullyConnectedLayer> fc, out;
};

struct DiscriminatorOptions {
  int64_t c_dim = 0;  // 0: unconditioned
  int64_t img_resolution = 64, img_channels = 3;
  int64_t channel_base = 32768, channel_max = 512;
  int64_t mapping_layers = 8;
  double mapping_lr_multiplier = 0.01;
  int64_t mbstd_group_size = 4;
};

class Discriminator : public Module {
 public:
  Discriminator(const DiscriminatorOptions& opt, Generator& gen, DType dtype = DType::f32);
  // img [N, img_channels, R, R], c [N, c_dim] (undefined when c_dim 0) -> logits [N, 1].
  Tensor forward(const Tensor& img, const Tensor& c);

  DiscriminatorOptions options;
  int64_t cmap_dim = 0;
  std::vector<std::shared_ptr<DiscriminatorBlock>> blocks;
  std::shared_ptr<MappingNetwork> mapping;  // null when unconditioned
  std::shared_ptr<DiscriminatorEpilogue> b4;
};

}  // namespace hf::stylegan2
