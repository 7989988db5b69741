// The resnet discriminator with projection conditioning (paper §3.2; stylegan2-ada-pytorch training/networks.py).
#include "models/stylegan2/discriminator.h"

#include <cmath>

#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/ops/ops.h"
#include "models/stylegan2/minibatch_std.h"
#include "models/stylegan2/synthesis_network.h"

namespace hf::stylegan2 {

DiscriminatorBlock::DiscriminatorBlock(int64_t in, int64_t tmp, int64_t out, int64_t res, int64_t img_ch,
                                       Generator& gen, DType dtype)
    : in_channels(in), tmp_channels(tmp), out_channels(out), resolution(res), img_channels(img_ch) {
  if (in == 0)
    fromrgb = register_module("fromrgb",
                              std::make_shared<Conv2dLayer>(img_ch, tmp, 1, Activation::lrelu, gen, true, 1, dtype));
  conv0 = register_module("conv0", std::make_shared<Conv2dLayer>(tmp, tmp, 3, Activation::lrelu, gen, true, 1, dtype));
  conv1 = register_module("conv1", std::make_shared<Conv2dLayer>(tmp, out, 3, Activation::lrelu, gen, true, 2, dtype));
  skip = register_module("skip", std::make_shared<Conv2dLayer>(tmp, out, 1, Activation::linear, gen, false, 2, dtype));
}

Tensor DiscriminatorBlock::forward(const Tensor& x_in) const {
  Tensor x = x_in;
  if (in_channels == 0) {
    check_shape(x_in, {-1, img_channels, resolution, resolution}, "DiscriminatorBlock");
    x = fromrgb->forward(x_in);
  } else {
    check_shape(x_in, {-1, in_channels, resolution, resolution}, "DiscriminatorBlock");
  }
  const double g = std::sqrt(0.5);
  const Tensor y = skip->forward(x, g);
  x = conv0->forward(x);
  x = conv1->forward(x, g);
  return y + x;
}

DiscriminatorEpilogue::DiscriminatorEpilogue(int64_t in, int64_t cmap, int64_t group, Generator& gen, DType dtype)
    : in_channels(in), cmap_dim(cmap), mbstd_group_size(group) {
  conv = register_module("conv", std::make_shared<Conv2dLayer>(in + 1, in, 3, Activation::lrelu, gen, true, 1, dtype));
  fc = register_module("fc", std::make_shared<FullyConnectedLayer>(in * 16, in, Activation::lrelu, gen,
                                                                  EqualizedLinearOptions{}, dtype));
  out = register_module("out", std::make_shared<FullyConnectedLayer>(in, cmap == 0 ? 1 : cmap, Activation::linear,
                                                                   gen, EqualizedLinearOptions{}, dtype));
}

Tensor DiscriminatorEpilogue::forward(const Tensor& x_in, const Tensor& cmap) const {
  check_shape(x_in, {-1, in_channels, 4, 4}, "DiscriminatorEpilogue");
  Tensor x = minibatch_std(x_in, mbstd_group_size, 1);
  x = conv->forward(x);
  x = fc->forward(flatten(x, 1));
  x = out->forward(x);
  if (cmap_dim > 0) {
    check_shape(cmap, {x.size(0), cmap_dim}, "DiscriminatorEpilogue (cmap)");
    x = sum(x * cmap, {1}, true) * (1.0 / std::sqrt(static_cast<double>(cmap_dim)));
  }
  return x;
}

Discriminator::Discriminator(const DiscriminatorOptions& opt, Generator& gen, DType dtype) : options(opt) {
  const int64_t R = opt.img_resolution;
  HF_CHECK(R >= 8 && (R & (R - 1)) == 0, "Discriminator: resolution ", R, " should be a power of two >= 8");
  auto ch = [&](int64_t res) { return channels_at(res, opt.channel_base, opt.channel_max); };
  cmap_dim = opt.c_dim > 0 ? ch(4) : 0;
  for (int64_t res = R; res >= 8; res /= 2) {
    const int64_t in = res < R ? ch(res) : 0;
    blocks.push_back(register_module(
        "b" + std::to_string(res),
        std::make_shared<DiscriminatorBlock>(in, ch(res), ch(res / 2), res, opt.img_channels, gen, dtype)));
  }
  if (opt.c_dim > 0)
    mapping = register_module(
        "mapping", std::make_shared<MappingNetwork>(
                       MappingOptions{.z_dim = 0, .c_dim = opt.c_dim, .w_dim = cmap_dim, .num_ws = 0,
                                      .num_layers = opt.mapping_layers,
                                      .lr_multiplier = opt.mapping_lr_multiplier, .track_w_avg = false},
                       gen, dtype));
  b4 = register_module("b4", std::make_shared<DiscriminatorEpilogue>(ch(4), cmap_dim, opt.mbstd_group_size, gen,
                                                                     dtype));
}

Tensor Discriminator::forward(const Tensor& img, const Tensor& c) {
  check_shape(img, {-1, options.img_channels, options.img_resolution, options.img_resolution}, "Discriminator");
  Tensor x = img;
  for (const auto& b : blocks) x = b->forward(x);
  Tensor cmap;
  if (mapping) cmap = mapping->forward(Tensor(), c);
  return b4->forward(x, cmap);
}

}  // namespace hf::stylegan2
