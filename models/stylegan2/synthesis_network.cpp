// SynthesisBlock and SynthesisNetwork, skip architecture (paper §3.2; stylegan2-ada-pytorch training/networks.py).
#include "models/stylegan2/synthesis_network.h"

#include <algorithm>

#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/nn/init.h"
#include "framework/ops/ops.h"

namespace hf::stylegan2 {

int64_t channels_at(int64_t res, int64_t channel_base, int64_t channel_max) {
  return std::min(channel_base / res, channel_max);
}

SynthesisBlock::SynthesisBlock(int64_t in, int64_t out, int64_t w_dim, int64_t res, int64_t img_channels,
                               Generator& gen, DType dtype)
    : in_channels(in), out_channels(out), resolution(res), num_conv(in == 0 ? 1 : 2) {
  HF_CHECK(out > 0, "SynthesisBlock b", res, ": no channels (raise channel_base or channel_max)");
  if (in == 0) {
    constant = Tensor::empty({out, res, res}, dtype);
    init::normal_(constant, gen);
    constant = register_parameter("const", constant);
  } else {
    conv0 = register_module("conv0", std::make_shared<SynthesisLayer>(in, out, w_dim, res, 2, gen, dtype));
  }
  conv1 = register_module("conv1", std::make_shared<SynthesisLayer>(out, out, w_dim, res, 1, gen, dtype));
  torgb = register_module("torgb", std::make_shared<ToRGBLayer>(out, img_channels, w_dim, gen, dtype));
  resample_filter = register_buffer("resample_filter", setup_filter({1, 3, 3, 1}, true, false, 1.0, {}, dtype));
}

std::pair<Tensor, Tensor> SynthesisBlock::forward(const Tensor& x_in, const Tensor& img_in, const Tensor& ws,
                                                  const Noise& noise) const {
  check_shape(ws, {-1, num_conv + num_torgb, -1}, "SynthesisBlock");
  const int64_t N = ws.size(0);
  Tensor x;
  if (in_channels == 0) {
    x = expand(unsqueeze(constant, 0), {N, out_channels, resolution, resolution});
    x = conv1->forward(x, select(ws, 1, 0), noise);
  } else {
    check_shape(x_in, {-1, in_channels, resolution / 2, resolution / 2}, "SynthesisBlock");
    x = conv0->forward(x_in, select(ws, 1, 0), noise);
    x = conv1->forward(x, select(ws, 1, 1), noise);
  }
  Tensor img = img_in.defined() ? upsample2d(img_in, resample_filter) : Tensor();
  const Tensor y = torgb->forward(x, select(ws, 1, num_conv));
  img = img.defined() ? img + y : y;
  return {x, img};
}

SynthesisNetwork::SynthesisNetwork(int64_t w_dim_, int64_t img_res, int64_t img_ch, int64_t channel_base,
                                   int64_t channel_max, Generator& gen, DType dtype)
    : w_dim(w_dim_), img_resolution(img_res), img_channels(img_ch) {
  HF_CHECK(img_res >= 4 && (img_res & (img_res - 1)) == 0, "SynthesisNetwork: resolution ", img_res,
           " should be a power of two >= 4");
  int64_t in = 0;
  for (int64_t res = 4; res <= img_res; res *= 2) {
    const int64_t out = channels_at(res, channel_base, channel_max);
    blocks.push_back(register_module("b" + std::to_string(res),
                                     std::make_shared<SynthesisBlock>(in, out, w_dim, res, img_ch, gen, dtype)));
    num_ws += blocks.back()->num_conv;
    in = out;
  }
  num_ws += blocks.back()->num_torgb;
}

Tensor SynthesisNetwork::forward(const Tensor& ws, const Noise& noise) const {
  check_shape(ws, {-1, num_ws, w_dim}, "SynthesisNetwork");
  Tensor x, img;
  int64_t w_idx = 0;
  for (const auto& b : blocks) {
    const Tensor block_ws = slice(ws, 1, w_idx, w_idx + b->num_conv + b->num_torgb);
    std::tie(x, img) = b->forward(x, img, block_ws, noise);
    w_idx += b->num_conv;
  }
  return img;
}

}  // namespace hf::stylegan2
