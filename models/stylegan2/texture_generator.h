// The texture generator G (paper §3.2: G([z_g, z_t]) -> M (3 channels) and H (1); spec §3.1-3.3): StyleGAN2's
// mapping network (z_t normalised; z_g embedded, normalised and concatenated) and skip synthesis network with four
// output channels, split into M and H. Children `mapping` and `synthesis`, as stylegan2-ada names them. The UV-space
// baseline (models/uv_baseline, spec §8) is the same generator with six output channels (C and a position map).
#pragma once
#include <cstdint>
#include <memory>

#include "framework/nn/module.h"
#include "models/stylegan2/mapping_network.h"
#include "models/stylegan2/stylegan2_options.h"
#include "models/stylegan2/synthesis_network.h"

namespace hf::stylegan2 {

inline constexpr int64_t kTextureChannels = 4;  // M (melanin, hemoglobin, residual) and H

class TextureGenerator : public Module {
 public:
  // c_dim: the z_g size (0 when options.conditioning is none: then G has no z_g embedding); img_channels: the
  // output channels (M and H for the texture stage).
  TextureGenerator(const StyleGan2Options& options, int64_t resolution, int64_t c_dim, Generator& gen,
                   DType dtype = DType::f32, int64_t img_channels = kTextureChannels);

  // z_t [N, z_dim], z_g [N, c_dim] (undefined when unconditioned) -> ws [N, num_ws, w_dim].
  Tensor map(const Tensor& z_t, const Tensor& z_g, double psi = 1.0, bool update_w_avg = false);
  // ws -> image [N, img_channels, R, R] in G's [-1, 1] scale (no output activation).
  Tensor synthesize(const Tensor& ws, const Noise& noise) const;
  Tensor forward(const Tensor& z_t, const Tensor& z_g, double psi, const Noise& noise) {
    return synthesize(map(z_t, z_g, psi), noise);
  }

  int64_t num_ws() const { return synthesis->num_ws; }
  StyleGan2Options options;
  int64_t resolution, c_dim, img_channels;
  std::shared_ptr<MappingNetwork> mapping;
  std::shared_ptr<SynthesisNetwork> synthesis;
};

// The melanin/hemoglobin map M (channels 0-2) and the detail map H (channel 3) of G's output.
Tensor melanin_map(const Tensor& img);
Tensor detail_map(const Tensor& img);

}  // namespace hf::stylegan2
