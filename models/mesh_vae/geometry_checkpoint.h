// The geometry generator F's checkpoint layout (paper §3.1; spec §2.2; issue 6): everything needed to use the
// part-based VAE without the dataset — the template (topology, UVs, part labels, landmarks, masks, identity basis),
// the architecture and hierarchy factors, the label classes and the per-class statistics of the training subjects'
// encoder means — stored as the module's buffers (the checkpoint format holds tensors), under these dotted names:
//   vae.*                                 PartVae parameters and its scaler buffers
//   arch.{cheb_k,part_latent}             int64 [1]; arch.{encoder_channels,decoder_channels,full_factors,
//                                         part_factors} int64 [n]; arch.mirror_hierarchy int64 [1] = 1 only when
//                                         the hierarchy was decimated mirror-symmetrically (absent: plain QSlim)
//   template.{positions f32 [V,3], faces i64 [F,3], uvs f32 [T,2], face_uvs i64 [F,3], vertex_part i64 [V],
//            masks u8 [5,R,R], landmarks i64 [L], identity_basis f32 [K,V,3] (when the template has one)}
//   template.{name,attribution,landmark_names,hash}   UTF-8 bytes (u8 [n]; landmark names joined by '\n')
//   labels.<label>                        UTF-8 bytes: the label's class names, by value, joined by '\n'
//   latent_stats.<group>.{mean,std}       f32 [P*d]: over the training subjects of the group (population std)
//   latent_stats.<group>.count            int64 [1]
// A group is "all" (every training subject) or "label=class" pairs joined by ',' in label-name order
// (class_group_name), for every single label value and every combination of two or more labels' values present in
// the training split.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "datasets/template/head_template.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/nn/module.h"
#include "models/mesh_vae/class_statistics.h"
#include "models/mesh_vae/part_vae.h"

namespace hf::mesh_vae {

inline constexpr const char* kGeometryModelType = "part_vae";

// Writers: each registers one part of the layout as buffers of `holder` (the module registered under the part's
// prefix: "arch", "template", "labels").
// `mirrored`: the hierarchy was decimated mirror-symmetrically, recorded as arch.mirror_hierarchy = 1 (absent: plain).
void register_arch_buffers(Module& holder, const PartVaeConfig& cfg, bool mirrored);
void register_template_buffers(Module& holder, const data::HeadTemplate& t);
// The template of register_template_buffers back from a checkpoint's buffers (names "template.*"), its hash checked;
// errors name `file` (the UV baseline's checkpoint carries its template the same way).
data::HeadTemplate read_template_buffers(const std::filesystem::path& file, const NamedTensors& buffers);
void register_label_buffers(Module& holder, const std::vector<LabelClasses>& labels);
// One group's statistics under `holder` ("latent_stats.<group>"): mean 0, std 1, count 0 until filled.
struct ClassStatisticsBuffers {
  Tensor mean, std, count;
};
ClassStatisticsBuffers register_class_statistics_buffers(Module& holder, int64_t latent_dim);

// A checkpoint of the geometry stage read back: what the module is rebuilt from, and the state to load into it.
struct GeometryCheckpoint {
  io::Checkpoint checkpoint;
  data::HeadTemplate head_template;  // its recorded hash checked
  PartVaeConfig arch;
  std::vector<LabelClasses> labels;
  std::vector<ClassRequest> groups;  // the classes of every latent_stats.<group>, in stored order
};

// Errors name `file`: another model type, a missing buffer, a damaged template.
GeometryCheckpoint read_geometry_checkpoint(const std::filesystem::path& file);

}  // namespace hf::mesh_vae
