// The geometry generator F as a checkpoint holds it (paper §3.1; spec §2.2; issue 6): the part-based VAE plus
// everything needed to use it without the dataset — the template (topology, UVs, part labels, landmarks, masks,
// identity basis), the architecture and hierarchy factors, the label classes, and per-group statistics of the
// training subjects' encoder means for class-conditional sampling (spec §2.2 "Sampling").
//
// All of it is stored as the module's buffers (the checkpoint format holds tensors), under these dotted names:
//   vae.*                                 PartVae parameters and its scaler buffers
//   arch.{cheb_k,part_latent}             int64 [1]; arch.{encoder_channels,decoder_channels,full_factors,
//                                         part_factors} int64 [n]
//   template.{positions f32 [V,3], faces i64 [F,3], uvs f32 [T,2], face_uvs i64 [F,3], vertex_part i64 [V],
//            masks u8 [5,R,R], landmarks i64 [L], identity_basis f32 [K,V,3] (when the template has one)}
//   template.{name,attribution,landmark_names,hash}   UTF-8 bytes (u8 [n]; landmark names joined by '\n')
//   labels.<label>                        UTF-8 bytes: the label's class names, by value, joined by '\n'
//   latent_stats.<group>.{mean,std}       f32 [P*d]: over the training subjects of the group (population std)
//   latent_stats.<group>.count            int64 [1]
// A group is "all" (every training subject) or "label=class" pairs joined by ',' in label-name order, for every
// single label value and every combination of two or more labels' values present in the training split.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "datasets/dataset/head_dataset.h"
#include "datasets/template/head_template.h"
#include "framework/nn/module.h"
#include "models/mesh_vae/mesh_hierarchy.h"
#include "models/mesh_vae/part_vae.h"

namespace hf::mesh_vae {

inline constexpr const char* kGeometryModelType = "part_vae";

struct LabelClasses {
  std::string name;
  std::vector<std::string> classes;  // by value
};

// label=class pairs, sorted by label name; empty = every subject ("all").
using LatentGroupKey = std::vector<std::pair<std::string, std::string>>;
std::string latent_group_name(const LatentGroupKey& key);  // "all", "age=old", "age=old,gender=female"

struct LatentStats {
  Tensor mean, std;  // f32 [P*d]
  int64_t count = 0;
};

// Every group present among `subjects` of `data` (all, each value of each label, each combination of 2+ labels).
std::vector<LatentGroupKey> latent_groups(const data::GeometryData& data, const std::vector<int64_t>& subjects);

class GeometryModel : public Module {
 public:
  GeometryModel(const data::HeadTemplate& tmpl, const TemplateHierarchy& hierarchy, const PartVaeConfig& cfg,
                std::vector<LabelClasses> labels, const std::vector<LatentGroupKey>& groups, Generator& gen);

  // Reads a `part_vae` checkpoint written by the geometry stage: rebuilds the template from its buffers, the
  // hierarchy from it and the stored factors (through `hierarchy_cache` when given), and loads every tensor.
  static std::unique_ptr<GeometryModel> load(const std::filesystem::path& checkpoint,
                                             const std::filesystem::path& hierarchy_cache = {});

  PartVae& vae() { return *vae_; }
  const PartVae& vae() const { return *vae_; }
  const data::HeadTemplate& head_template() const { return tmpl_; }
  const std::vector<LabelClasses>& labels() const { return labels_; }
  // Group names in registration order ("all" first).
  std::vector<std::string> group_names() const;
  bool has_group(const std::string& name) const;
  LatentStats latent_stats(const std::string& name) const;  // hf::Error listing the groups when absent

  // Encoder means (no grad) of `subjects` of `data` [N, P*d], in batches.
  Tensor encode_means(const Tensor& vertices_cm, int64_t batch = 16) const;
  // Fills every group's statistics from the encoder means of `subjects` (the training split).
  void update_latent_stats(const data::GeometryData& data, const std::vector<int64_t>& subjects);

 private:
  struct Group {
    LatentGroupKey key;
    Tensor mean, std, count;
  };
  data::HeadTemplate tmpl_;
  std::vector<LabelClasses> labels_;
  std::shared_ptr<PartVae> vae_;
  std::vector<Group> groups_;
};

}  // namespace hf::mesh_vae
