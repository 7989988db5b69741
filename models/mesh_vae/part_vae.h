// The part-based mesh VAE F (paper §3.1; Aliari et al. 2023, "Face Editing Using Part-Based Optimization of the
// Latent Space", official code src/models/neural_face.py; spec §2.2), built from COMA blocks (Ranjan et al. 2018):
// one encoder per part on the part's sub-mesh (2 x [ChebConv -> ELU -> D], then linear mu and log sigma^2), z_g the
// concatenation of the part latents, and one decoder for the whole mesh
// (Linear -> [U -> ChebConv -> ELU] x L -> ChebConv to 3 channels, linear).
// Inputs and outputs are standardised vertices; the per-coordinate scaler (StandardScaler over the flattened
// coordinates of the training split) lives in the buffers `scaler_mean` / `scaler_std` [V, 3].
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/rng.h"
#include "framework/io/config/options.h"
#include "framework/nn/linear.h"
#include "framework/nn/module.h"
#include "framework/nn/module_list.h"
#include "models/mesh_vae/cheb_conv.h"
#include "models/mesh_vae/hierarchy/mesh_hierarchy.h"

namespace hf::mesh_vae {

// The architecture (model type `part_vae`); each field's key, range and help are in part_vae_options().
struct PartVaeConfig {
  int64_t cheb_k = 6;
  std::vector<int64_t> encoder_channels{16, 32};  // one ChebConv + down-sampling per entry (part_factors.size())
  int64_t part_latent = 8;
  std::vector<int64_t> decoder_channels{32, 16};  // one up-sampling + ChebConv per entry (full_factors.size())
  std::vector<int64_t> full_factors{2, 2}, part_factors{2, 2};
  std::filesystem::path hierarchy_cache;  // a run-time option: not part of the checkpoint's record
  // off, on or auto (MirrorHierarchy). Recorded apart (geometry_checkpoint.h): the buffer arch.mirror_hierarchy only
  // when the hierarchy was built mirrored, so checkpoints written before the option load as they were trained.
  std::string mirror_hierarchy = "off";
};

// The options of PartVaeConfig, declared once: the config schema of `model: {type: part_vae}`, its reading and the
// checkpoint's `arch.*` record all come from this list.
const OptionList<PartVaeConfig>& part_vae_options();

// An encoder's output: the posterior's mean and log-variance.
struct Encoded {
  Tensor mu, logvar;  // [B, d] for one part; [B, P * d] for PartVae, part blocks in part_names() order
};

// One part's encoder: its own sub-mesh hierarchy.
class PartEncoder : public Module {
 public:
  PartEncoder(const PartMesh& part, const PartVaeConfig& cfg, Generator& gen, DType dtype);
  // x: [B, V_part, 3] standardised -> mu, logvar [B, part_latent].
  Encoded forward(const Tensor& x) const;

  int64_t num_vertices;  // V_part
  std::shared_ptr<ModuleList<ChebConv>> convs;
  std::vector<SparseMatrixPtr> down;
  std::shared_ptr<Linear> mu, logvar;
};

// The decoder of the whole mesh.
class MeshDecoder : public Module {
 public:
  MeshDecoder(const MeshHierarchy& full, int64_t latent_dim, const PartVaeConfig& cfg, Generator& gen, DType dtype);
  Tensor forward(const Tensor& z) const;  // [B, latent] -> [B, V, 3] standardised

  int64_t coarse_vertices, coarse_channels;
  std::shared_ptr<Linear> fc;
  std::shared_ptr<ModuleList<ChebConv>> convs;  // the up-sampling blocks' convolutions
  std::vector<SparseMatrixPtr> up;              // up[i]: level L-i -> level L-i-1
  std::shared_ptr<ChebConv> out;
};

class PartVae : public Module {
 public:
  // Weights from `gen` (Xavier-uniform, zero biases); the scaler starts as mean 0, std 1 (set_scaler fits it).
  PartVae(const TemplateHierarchy& hierarchy, const PartVaeConfig& cfg, Generator& gen, DType dtype = DType::f32);
  // A fixed default stream, for callers that load weights right after (a checkpoint).
  PartVae(const TemplateHierarchy& hierarchy, const PartVaeConfig& cfg);

  Encoded encode(const Tensor& x_std) const;  // x_std: [B, V, 3] standardised
  Tensor decode(const Tensor& z) const;       // z: [B, P * d] -> [B, V, 3] standardised
  // z = mu + eps * exp(logvar / 2), eps ~ N(0, I) from gen.
  static Tensor reparameterise(const Encoded& e, Generator& gen);

  // The scaler: mean and std [V, 3] (std entries <= 1e-8 are treated as 1, as StandardScaler does for constant
  // features). Fitting it on vertices [S, V, 3] (cm) of the training subjects.
  void set_scaler(const Tensor& mean, const Tensor& std);
  void fit_scaler(const Tensor& vertices_cm);
  Tensor standardise(const Tensor& vertices_cm) const;  // [B, V, 3] -> standardised
  Tensor unstandardise(const Tensor& x_std) const;      // standardised -> cm

  int64_t latent_dim() const { return num_parts() * cfg_.part_latent; }
  int64_t part_latent() const { return cfg_.part_latent; }
  int64_t num_parts() const { return static_cast<int64_t>(encoders_.size()); }
  int64_t num_vertices() const { return num_vertices_; }
  // Template vertex indices of part p's sub-mesh (its encoder's input).
  const std::vector<int64_t>& part_vertices(int64_t p) const;
  const PartVaeConfig& config() const { return cfg_; }
  const std::vector<std::shared_ptr<PartEncoder>>& encoders() const { return encoders_; }
  const MeshDecoder& decoder() const { return *decoder_; }

  Tensor scaler_mean, scaler_std;  // buffers [V, 3]

 private:
  PartVaeConfig cfg_;
  int64_t num_vertices_;
  std::vector<std::vector<int64_t>> part_vertices_;
  std::vector<Tensor> part_index_;  // int64 [V_part]
  std::vector<std::shared_ptr<PartEncoder>> encoders_;
  std::shared_ptr<MeshDecoder> decoder_;
};

}  // namespace hf::mesh_vae
