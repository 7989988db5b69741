// The texture generator G (paper §3.2; stylegan2-ada-pytorch training/networks.py Generator).
#include "models/stylegan2/texture_generator.h"

#include "framework/core/error.h"
#include "framework/ops/ops.h"

namespace hf::stylegan2 {

TextureGenerator::TextureGenerator(const StyleGan2Options& opt, int64_t res, int64_t c, Generator& gen, DType dtype,
                                   int64_t channels)
    : options(opt), resolution(res), c_dim(opt.conditioned() ? c : 0), img_channels(channels) {
  HF_CHECK(!opt.conditioned() || c > 0, "TextureGenerator: conditioning zg needs the z_g size, got ", c);
  // Synthesis first, as stylegan2-ada builds it, so num_ws is known to the mapping.
  auto syn = std::make_shared<SynthesisNetwork>(opt.w_dim, res, img_channels, opt.channel_base, opt.channel_max,
                                                gen, dtype);
  synthesis = register_module("synthesis", syn);
  mapping = register_module(
      "mapping", std::make_shared<MappingNetwork>(
                     MappingOptions{.z_dim = opt.z_dim, .c_dim = c_dim, .w_dim = opt.w_dim, .num_ws = syn->num_ws,
                                    .num_layers = opt.mapping_layers, .lr_multiplier = opt.mapping_lr_multiplier,
                                    .track_w_avg = true, .w_avg_beta = opt.w_avg_beta},
                     gen, dtype));
}

Tensor TextureGenerator::map(const Tensor& z_t, const Tensor& z_g, double psi, bool update_w_avg) {
  return mapping->forward(z_t, c_dim > 0 ? z_g : Tensor(), psi, update_w_avg);
}

Tensor TextureGenerator::synthesize(const Tensor& ws, const Noise& noise) const {
  return synthesis->forward(ws, noise);
}

Tensor melanin_map(const Tensor& img) { return slice(img, 1, 0, 3); }
Tensor detail_map(const Tensor& img) { return slice(img, 1, 3, 4); }

}  // namespace hf::stylegan2
