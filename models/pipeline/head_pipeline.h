// A trained pipeline loaded for inference (paper §3, Fig. 2): F makes the geometry from z_g, G makes M and H from
// (z_g, z_t), and the translators derive the rest — A = G_A(M, α) (§3.3), C = G_C(A, H) (§3.3, A and H upsampled
// bilinearly to G_C's resolution), S = G_Es(C) and the displacement G_En(C) (§3.4; G_En in overlapping cross-faded
// tiles of its training patch), and the normal map N from the displacement by spectral derivatives (§3.4). Every
// network in eval mode and G with constant noise, so a head is reproducible.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "framework/core/tensor.h"
#include "models/mesh_vae/geometry_generator.h"
#include "models/pipeline/pipeline_file.h"
#include "models/pix2pix/translator_model.h"
#include "models/stylegan2/texture_checkpoint.h"

namespace hf::pipeline {

// The maps the translators derive from M, H and α, in the dataset's units (docs/datasets.md), one head each:
// A, C float32 [3, R, R] sRGB-encoded; S [1, R, R] in [0, 1]; displacement [1, R, R] in cm; N [3, R, R] unit
// tangent-space normals (OpenGL convention). A at G's resolution; C, S, displacement and N at the output one.
struct DerivedMaps {
  Tensor color_A, reflectance_C, specular_S, displacement, normal_N;
};

class HeadPipeline {
 public:
  // Reads PIPE/pipeline.yaml and loads every stage's checkpoint (errors name the pipeline and the file).
  static std::unique_ptr<HeadPipeline> open(const std::filesystem::path& pipe);

  const PipelineFile& file() const { return file_; }
  const std::filesystem::path& path() const { return path_; }  // pipeline.yaml
  mesh_vae::GeometryGenerator& geometry() const { return *geometry_; }
  stylegan2::LoadedTexture& texture() const { return *texture_; }
  // The texture resolutions the pipeline can write (G_C's; later stages add theirs), ascending.
  std::vector<int64_t> output_resolutions() const;
  // hf::Error naming --texture-res and listing output_resolutions() unless `texture_res` is one of them.
  void check_texture_res(int64_t texture_res) const;

  // G_A: M [3, R, R] (linear [0, 1]) and the skin-tone scalar alpha -> A [3, R, R].
  Tensor color_map(const Tensor& melanin_map, double skin_tone_alpha) const;
  // G_C: A [3, R, R] and H [1, R, R] -> C [3, R', R'], R' = max(R, G_C's trained resolution).
  Tensor reflectance_map(const Tensor& color_map, const Tensor& detail_map) const;
  Tensor specular_map(const Tensor& reflectance) const;      // G_Es: C -> S [1, R, R]
  Tensor displacement_map(const Tensor& reflectance) const;  // G_En: C -> displacement [1, R, R] (cm)
  // N [3, R, R] of a displacement [1, R, R] whose texels span G_En's texel length scaled to R.
  Tensor normal_map(const Tensor& displacement) const;

  // Everything after M and H; `texture_res` one of output_resolutions() (hf::Error listing them otherwise).
  DerivedMaps derive(const Tensor& melanin_map, const Tensor& detail_map, double skin_tone_alpha,
                     int64_t texture_res) const;
  // The derived maps of an edit: each map changes by its network's difference, C' = C + G_C(A', H') - G_C(A, H),
  // and likewise S, the displacement and N (N + n(D') - n(D), renormalised), so texels no network made keep
  // what the edit did not touch. `before` holds the head's current maps (at texture_res).
  DerivedMaps derive_edit(const DerivedMaps& before, const Tensor& color_map, const Tensor& detail_map,
                          const Tensor& edited_color_map, const Tensor& edited_detail_map) const;

 private:
  HeadPipeline() = default;
  const pix2pix::TranslatorModel& translator(const std::string& stage) const;
  Tensor derive_from_reflectance(const Tensor& reflectance, DerivedMaps& out) const;

  std::filesystem::path path_;
  PipelineFile file_;
  std::unique_ptr<mesh_vae::GeometryGenerator> geometry_;
  std::unique_ptr<stylegan2::LoadedTexture> texture_;
  std::vector<std::pair<std::string, pix2pix::LoadedTranslator>> translators_;
};

}  // namespace hf::pipeline
