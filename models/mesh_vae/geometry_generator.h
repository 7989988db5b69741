// Using a trained geometry generator F (paper §3.1; Aliari et al. 2023; spec §2.2): a checkpoint loaded with what
// the verbs record (parameter hash, template hash, class statistics), meshes encoded to their z_g (encoder μ,
// spec §10.2) after the same rigid alignment as `prepare`, latents decoded to template meshes in cm, and one part's
// latent block resampled while every other block is kept (per-part editing).
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "datasets/template/head_template.h"
#include "framework/core/tensor.h"
#include "framework/io/mesh/mesh.h"
#include "models/mesh_vae/geometry_model.h"
#include "models/mesh_vae/latent_stats.h"

namespace hf::mesh_vae {

struct LoadedGeometry {
  std::filesystem::path checkpoint;
  std::unique_ptr<GeometryModel> model;
  std::string params_sha256;  // over the model's parameters (io::tensors_sha256)
  std::string template_hash;
  std::unique_ptr<ClassLatentStats> stats;

  const data::HeadTemplate& head_template() const { return model->head_template(); }
  int64_t part_latent() const { return model->vae().part_latent(); }
  int64_t latent_dim() const { return model->vae().latent_dim(); }
};

// The per-group statistics of the encoder means a geometry model holds, for sampling.
ClassLatentStats class_latent_stats(const GeometryModel& model);

// Loads a geometry checkpoint; its mesh hierarchy is cached beside it (mesh_hierarchy.h5 in its folder) when that
// folder is writable, so later loads skip the decimation.
LoadedGeometry load_geometry(const std::filesystem::path& checkpoint);

// Encoder means (no gradient) of meshes in cm: vertices [N, V, 3] -> [N, D].
Tensor encode_means(const LoadedGeometry& g, const Tensor& vertices_cm);
// Decodes latents [N, D] (no gradient) -> vertices [N, V, 3] in cm.
Tensor decode_vertices(const LoadedGeometry& g, const Tensor& z);

// A mesh of the template's topology -> its z_g: checks the topology (hf::Error naming `what`), aligns it rigidly to
// the template's positions (Kabsch, no scale; datasets/prepare/rigid_align.h), encodes. [D]
std::vector<float> encode_mesh(const LoadedGeometry& g, const io::TriMesh& mesh, const std::string& what);

// The template mesh (faces, UVs) with the positions of `vertices` (float32 [V, 3], cm).
io::TriMesh template_mesh_with(const data::HeadTemplate& t, const Tensor& vertices);

// Index of a part in part_names(); hf::Error listing the valid names otherwise.
int64_t part_index(const std::string& name);

// z with block `part` (part_latent numbers) replaced by a draw from `dist` restricted to that block
// (mean + truncation · std ⊙ ε, ε from `gen`); every other number is copied unchanged.
std::vector<float> resample_part(const std::vector<float>& z, int64_t part, int64_t part_latent,
                                 const LatentGaussian& dist, double truncation, Generator& gen);

}  // namespace hf::mesh_vae
