// One head's texture maps from G_ema (paper §3.2: G([z_g, z_t]) -> M, H), in the prepared dataset's units: M linear
// [0, 1] (G's [-1, 1] mapped back and clamped) and H in [0, 1]; constant per-layer noise, so a head is
// reproducible. Used by `generate --texture` and the texture metrics.
#pragma once
#include <filesystem>
#include <vector>

#include "framework/core/rng.h"
#include "models/stylegan2/texture_generator.h"

namespace hf::stylegan2 {

struct TextureMaps {
  Tensor melanin_map;  // float32 [N, 3, R, R]
  Tensor detail_map;   // float32 [N, 1, R, R]
};

// z_t [N, z_dim] and z_g [N, c_dim] (ignored by an unconditioned G), truncation psi (1: none).
TextureMaps generate_texture_maps(TextureGenerator& G, const Tensor& z_t, const Tensor& z_g, double psi);

// z_t ~ N(0, I) from gen (the head's own stream).
std::vector<float> draw_texture_latent(int64_t z_dim, Generator& gen);

// DIR/maps/melanin_M.exr (3 channels, float) and DIR/maps/detail_H.png (1 channel, 16-bit) of head n.
void write_texture_maps(const std::filesystem::path& dir, const TextureMaps& maps, int64_t n = 0);

}  // namespace hf::stylegan2
