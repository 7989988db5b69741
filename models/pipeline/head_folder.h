// A head folder for artists (design §4; docs/artist-workflow.md), as `generate --pipeline`, `retone` and `edit` write
// it: mesh.obj and latent.yaml (geometry, models/mesh_vae/latent_file.h), maps/ (below), head.yaml (this file's
// HeadRecord), preview.png. The maps, in the prepared dataset's units (docs/datasets.md):
//   maps/melanin_M.exr     3 channels float, linear [0, 1]            G's resolution
//   maps/detail_H.png      1 channel 16-bit, [0, 1]                   G's resolution
//   maps/color_A.png       3 channels 16-bit, sRGB-encoded           G's resolution
//   maps/reflectance_C.png 3 channels 16-bit, sRGB-encoded           the texture resolution
// (16-bit colour keeps an edit's small differences, which retone and edit read back.)
//   maps/specular_S.png    1 channel 16-bit, linear [0, 1]            the texture resolution
//   maps/displacement.exr  1 channel float, cm                       the texture resolution
//   maps/normal_N.png      3 channels 16-bit, (n + 1) / 2, OpenGL     the texture resolution
// A head made from a dataset's subject (`generate --subject`) has no latent.yaml (no network made its geometry) and
// also masks/beard.png (8-bit grey, white = beard, at H's resolution: what `edit --erase-mask` takes).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/tensor.h"
#include "models/pipeline/head_pipeline.h"

namespace hf::pipeline {

inline constexpr const char* kHeadFormat = "headforge-head";
inline constexpr int64_t kHeadVersion = 1;

// Every map of a head, [C, R, R] float32 each, in the units above.
struct HeadMaps {
  Tensor melanin_M, detail_H;
  DerivedMaps derived;
};

// head.yaml.
struct HeadRecord {
  std::string source;  // generate | retone | edit | subject
  std::vector<std::pair<std::string, std::string>> classes;
  std::optional<uint64_t> seed, stream;
  double skin_tone_alpha = 1.0;
  int64_t texture_res = 0;
  std::string pipeline;         // pipeline.yaml, absolute
  std::string pipeline_sha256;  // of its bytes
  std::string derived_from;     // retone / edit: the head folder it was made from
  std::string attribution;      // a real scan's licence line (CC BY), carried into exports
  std::string dataset;          // generate --subject: the prepared dataset (absolute) ...
  std::string subject;          // ... and the subject's id in it
  std::string template_name, template_hash;  // the mesh's template (--subject: the dataset's, any topology)
  bool untrained = false;       // the pipeline was written with --random-init
  std::vector<std::string> maps;  // the files under maps/, in the order above
};

// The map files, in the order above.
const std::vector<std::string>& head_map_files();

void write_head_maps(const std::filesystem::path& dir, const HeadMaps& maps);
// The maps after M and H only (retone and edit copy M and H bit for bit).
void write_derived_maps(const std::filesystem::path& dir, const DerivedMaps& derived);
// Errors name the file: missing, unreadable, another channel count.
HeadMaps read_head_maps(const std::filesystem::path& dir);

void write_head_record(const std::filesystem::path& dir, const HeadRecord& r);
HeadRecord read_head_record(const std::filesystem::path& dir);
// DIR holds mesh.obj and head.yaml: hf::Error "'DIR' is not a head folder (...)" otherwise.
void check_head_folder(const std::filesystem::path& dir);

}  // namespace hf::pipeline
