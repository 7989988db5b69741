// The UV-space StyleGAN2 baseline (paper §4, Table 1 "Baseline"; spec §8): one unconditional StyleGAN2 G making
// reflectance C (3 channels, sRGB-encoded) and a UV position map (3, position_map.h) jointly as one 6-channel map,
// judged by one discriminator D on all six; the whole head in one pass, no stitching or fusion. G, D and the
// layers are the texture stage's (models/stylegan2), so the comparison with ours is fair.
// Checkpoint (model type `uv_baseline`): children G, D and these buffers beside them:
//   arch.<option>         the stylegan2 options (conditioning none), arch.resolution int64 [1]
//   positions.mean        float32 [3], positions.scale float32 [1]: map = (x - mean) / scale, dataset units
//   template.*            the template (mesh_vae::register_template_buffers), whose UVs the geometry is read at
//   loss.pl_mean          float32 [1]: the path-length running mean
// The EMA module has the single child G (G_ema), so /ema/parameters/G.* mirrors the model's G.* entries.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "datasets/template/head_template.h"
#include "framework/nn/module.h"
#include "models/stylegan2/discriminator.h"
#include "models/stylegan2/texture_generator.h"
#include "models/uv_baseline/position_map.h"

namespace hf::uv_baseline {

inline constexpr const char* kModelType = "uv_baseline";
inline constexpr int64_t kChannels = 6;  // C (0-2), position map (3-5)

class UvBaselineGan : public Module {
 public:
  UvBaselineGan(const stylegan2::StyleGan2Options& options, int64_t resolution, const PositionEncoding& encoding,
                const data::HeadTemplate& tmpl, Generator& gen, DType dtype = DType::f32);

  stylegan2::StyleGan2Options options;
  int64_t resolution;
  std::shared_ptr<stylegan2::TextureGenerator> G;
  std::shared_ptr<stylegan2::Discriminator> D;
  Tensor pl_mean;  // buffer loss.pl_mean [1]
};

// The reflectance C (channels 0-2) and the position map (3-5) of G's output.
Tensor reflectance_map(const Tensor& img);
Tensor position_map(const Tensor& img);

// G_ema of a uv_baseline checkpoint, for generate, with what it records.
struct LoadedUvBaseline {
  std::shared_ptr<stylegan2::TextureGenerator> G;  // eval mode, no grad, the EMA weights
  stylegan2::StyleGan2Options options;
  int64_t resolution = 0;
  PositionEncoding encoding;
  data::HeadTemplate head_template;
  std::string params_sha256;  // of /model/parameters, as `info` prints it
  std::filesystem::path checkpoint;
};

// Errors name the file: missing, not a uv_baseline checkpoint, a missing buffer, no EMA weights.
LoadedUvBaseline load_uv_baseline(const std::filesystem::path& file);

// One generated head: C sRGB-encoded in [0, 1] [3, R, R] and the vertices read off the position map [V, 3].
struct UvBaselineHead {
  Tensor reflectance;
  Tensor vertices;
};

// z [1, z_dim], truncation psi (1: none); constant per-layer noise, so a head is reproducible.
UvBaselineHead generate_uv_baseline_head(const LoadedUvBaseline& model, const Tensor& z, double psi);

}  // namespace hf::uv_baseline
