// A trained pipeline loaded for inference (paper §3, Fig. 2): F makes the geometry from z_g, G makes M and H from
// (z_g, z_t), and the translators derive the rest — A = G_A(M, α) (§3.3), C = G_C(A, H) (§3.3, A and H upsampled
// bilinearly to G_C's resolution), S = G_Es(C) and the displacement G_En(C) (§3.4; G_En in overlapping cross-faded
// tiles of its training patch), and the normal map N from the displacement by spectral derivatives (§3.4); then the
// super-resolution networks (§3.5; superres_levels.h) bring C, S and the displacement to the texture resolution,
// tiled as `maps upscale` runs them, and N is recomputed from the upscaled displacement. Every network in eval mode
// and G with constant noise, so a head is reproducible.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "framework/core/tensor.h"
#include "models/mesh_vae/geometry_generator.h"
#include <string>
#include <utility>

#include "models/pipeline/pipeline_file.h"
#include "models/pipeline/superres_levels.h"
#include "models/pix2pix/translator_model.h"
#include "models/stylegan2/texture_checkpoint.h"
#include "models/superres/superres_model.h"

namespace hf::pipeline {

// The maps the translators derive from M, H and α, in the dataset's units (docs/datasets.md), one head each:
// A, C float32 [3, R, R] sRGB-encoded; S [1, R, R] in [0, 1]; displacement [1, R, R] in cm; N [3, R, R] unit
// tangent-space normals (OpenGL convention). A at G's resolution; C, S, displacement and N at the output one.
struct DerivedMaps {
  Tensor color_A, reflectance_C, specular_S, displacement, normal_N;
  // Wall seconds of each step that made them ("G_A", "G_C", "G_Es", "G_En", "SR C", "SR S", "SR displacement",
  // "normals"), in order: generate --verbose prints them.
  std::vector<std::pair<std::string, double>> seconds;
};

class HeadPipeline {
 public:
  // Reads PIPE/pipeline.yaml and loads every stage's checkpoint (errors name the pipeline and the file).
  static std::unique_ptr<HeadPipeline> open(const std::filesystem::path& pipe);

  const PipelineFile& file() const { return file_; }
  const std::filesystem::path& path() const { return path_; }  // pipeline.yaml
  mesh_vae::GeometryGenerator& geometry() const { return *geometry_; }
  stylegan2::LoadedTexture& texture() const { return *texture_; }
  // The texture resolutions the pipeline can write (G_C's, then each super-resolution level's), ascending.
  std::vector<int64_t> output_resolutions() const;
  // Whether the pipeline was written by `train --random-init` (its heads say untrained: true).
  bool untrained() const { return file_.untrained; }
  // hf::Error naming --texture-res and listing output_resolutions() unless `texture_res` is one of them.
  void check_texture_res(int64_t texture_res) const;

  // G_A: M [3, R, R] (linear [0, 1]) and the skin-tone scalar alpha -> A [3, R, R].
  Tensor color_map(const Tensor& melanin_map, double skin_tone_alpha) const;
  // G_C: A [3, R, R] and H [1, R, R] -> C [3, R', R'], R' = max(R, G_C's trained resolution).
  Tensor reflectance_map(const Tensor& color_map, const Tensor& detail_map) const;
  Tensor specular_map(const Tensor& reflectance) const;      // G_Es: C -> S [1, R, R]
  Tensor displacement_map(const Tensor& reflectance) const;  // G_En: C -> displacement [1, R, R] (cm)
  // N [3, R, R] of a displacement [1, R, R] whose texels span `texel_cm` (0: G_En's texel length scaled to R).
  Tensor normal_map(const Tensor& displacement, double texel_cm = 0) const;

  // The SR chain on one of superres_map_names() (values in the map's units, [C, r, r]) up to `texture_res`: each
  // level below or at it whose resolution the map has not reached runs the level's network for the map, the map
  // first resampled (bicubic, antialiased when shrinking) to the network's input resolution when it is not there;
  // a map already at a level's resolution skips it. C and S are clamped to [0, 1]. At G_C's resolution no network
  // runs and the map is only resampled to it when another size (the paper's G_En writes 1024²).
  Tensor upscale(const std::string& map, const Tensor& x, int64_t texture_res) const;

  // C, S and the displacement of `maps` (each at any resolution) through upscale() to `texture_res`, then N from the
  // upscaled displacement (normal_map with `texel_cm`, its texel length at texture_res; 0: G_En's): the last steps of
  // derive(), and what a prepared subject's maps go through (generate --subject). A stays as it is.
  void upscale_maps(DerivedMaps& maps, int64_t texture_res, double texel_cm = 0) const;

  // Everything after M and H; `texture_res` one of output_resolutions() (hf::Error listing them otherwise).
  DerivedMaps derive(const Tensor& melanin_map, const Tensor& detail_map, double skin_tone_alpha,
                     int64_t texture_res) const;
  // The derived maps of an edit: each map changes by its network's difference, C' = C + G_C(A', H') - G_C(A, H),
  // and likewise S, the displacement and N (N + n(D') - n(D), renormalised), so texels no network made keep what the
  // edit did not touch; above G_C's resolution through SR: C' = C + SR(G_C(A', H')) - SR(G_C(A, H)), S' =
  // S + SR(G_Es(C_net')) - SR(G_Es(C_net)), likewise the displacement. `before` holds the head's current maps, at
  // one of output_resolutions() (its C's size).
  DerivedMaps derive_edit(const DerivedMaps& before, const Tensor& color_map, const Tensor& detail_map,
                          const Tensor& edited_color_map, const Tensor& edited_detail_map) const;

 private:
  HeadPipeline() = default;
  const pix2pix::TranslatorModel& translator(const std::string& stage) const;

  std::filesystem::path path_;
  PipelineFile file_;
  std::unique_ptr<mesh_vae::GeometryGenerator> geometry_;
  std::unique_ptr<stylegan2::LoadedTexture> texture_;
  std::vector<std::pair<std::string, pix2pix::LoadedTranslator>> translators_;
  std::vector<superres::LoadedSuperres> superres_;  // in the pipeline's order
  std::vector<SuperresNetwork> superres_networks_;  // the same, as superres_levels() reads them
  std::vector<SuperresLevel> levels_;
};

}  // namespace hf::pipeline
