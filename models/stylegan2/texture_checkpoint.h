// The texture stage's checkpoint layout (paper §3.2; issue 11): the model is one Module with children G, D_M, D_H,
// D_MH and these buffers beside them:
//   arch.<option>              the stylegan2 options (stylegan2_options(): int64 / float64 / UTF-8 bytes)
//   arch.resolution            int64 [1]: R of the maps G makes
//   geometry.params_sha256     UTF-8 bytes: the geometry model F whose encoder means conditioned the run ("" when
//                              unconditioned)
//   geometry.z_g_dim           int64 [1]: the z_g size (0 when unconditioned)
//   loss.pl_mean               float32 [1]: the path-length running mean a (spec §3.5)
// The EMA module has the single child G (G_ema), so /ema/parameters/G.* mirrors the model's G.* entries.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "framework/io/checkpoint/checkpoint.h"
#include "framework/nn/module.h"
#include "models/stylegan2/discriminator.h"
#include "models/stylegan2/texture_generator.h"

namespace hf::stylegan2 {

// A discriminator of G's options judging `channels` channels at `res`, conditioned on c_dim numbers (0, or options
// unconditioned: none). The texture stage's D_M, D_H, D_MH and the UV baseline's D are built here.
DiscriminatorOptions discriminator_options(const StyleGan2Options& options, int64_t res, int64_t c_dim,
                                           int64_t channels);

// The trained model of stage `texture`: G and the three z_g-conditioned discriminators (paper §3.2).
class TextureGan : public Module {
 public:
  TextureGan(const StyleGan2Options& options, int64_t resolution, int64_t z_g_dim,
             const std::string& geometry_params_sha256, Generator& gen, DType dtype = DType::f32);

  StyleGan2Options options;
  int64_t resolution, z_g_dim;
  std::shared_ptr<TextureGenerator> G;
  std::shared_ptr<Discriminator> D_M, D_H, D_MH;
  Tensor pl_mean;  // buffer loss.pl_mean [1]
};

// The EMA holder: the single child G.
class TextureEma : public Module {
 public:
  explicit TextureEma(std::shared_ptr<TextureGenerator> g) : G(register_module("G", std::move(g))) {}
  std::shared_ptr<TextureGenerator> G;
};

// G_ema of a texture checkpoint, for the verbs, with what they record.
struct LoadedTexture {
  std::shared_ptr<TextureGenerator> G;  // eval mode, no grad, the EMA weights
  StyleGan2Options options;
  int64_t resolution = 0, z_g_dim = 0;
  std::string geometry_params_sha256;
  std::string params_sha256;  // of /model/parameters, as `info` prints it
  std::filesystem::path checkpoint;
};

// Errors name the file: not a stylegan2 checkpoint, a missing arch buffer, no EMA weights.
LoadedTexture load_texture_generator(const std::filesystem::path& file);

// G_ema of a loaded checkpoint `ck` of `file` (its /ema: the single child G), rebuilt from the recorded options, in
// eval mode without gradients; the texture stage's and the UV baseline's loaders share it. Errors name the file.
std::shared_ptr<TextureGenerator> restore_ema_generator(const std::filesystem::path& file, const io::Checkpoint& ck,
                                                        const StyleGan2Options& options, int64_t resolution,
                                                        int64_t c_dim, int64_t img_channels);

}  // namespace hf::stylegan2
