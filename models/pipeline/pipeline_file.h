// PIPE/pipeline.yaml: what `headforge train configs/*/pipeline.yaml` trained (paper §3: F, G, G_A, G_C, G_Es, G_En
// and the super-resolution networks), read by `generate --pipeline`, `retone` and `edit`:
//   format: headforge-pipeline
//   version: 1
//   stages:                       # in training order
//     <name>:                     # the stage config's file stem, also the run folder PIPE/<name>/
//       stage: geometry           # the stage type (geometry, texture, skin_tone, reflectance, ...)
//       config: "/abs/configs/small/geometry.yaml"
//       checkpoint: "geometry/checkpoints/ckpt-56.h5"   # relative to PIPE (the folder can move)
//       params_sha256: HEX
//   resolutions: {G: 64, C: 64, superres: [256], output: 256}   # G's maps, G_C's, the SR levels' (superres_levels.h;
//                                 # absent without SR stages), the highest the pipeline writes
//   untrained: true               # only when written by `train --random-init` (fresh weights, no data)
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hf::pipeline {

inline constexpr const char* kPipelineFormat = "headforge-pipeline";
inline constexpr int64_t kPipelineVersion = 1;

struct PipelineStage {
  std::string name;   // the run folder's name (the config's stem)
  std::string stage;  // the registered stage type
  std::string config;
  std::string checkpoint;  // relative to the pipeline folder
  std::string params_sha256;
};

struct PipelineFile {
  std::filesystem::path dir;  // the folder holding pipeline.yaml (set by read_pipeline_file)
  std::vector<PipelineStage> stages;
  int64_t res_G = 0, res_C = 0, res_output = 0;
  std::vector<int64_t> res_superres;  // the SR levels' output resolutions, ascending
  bool untrained = false;             // train --random-init

  // Every stage of type `stage`, in training order.
  std::vector<const PipelineStage*> all_of(const std::string& stage) const;

  // The stage of type `stage` (the first, in training order), or null.
  const PipelineStage* find(const std::string& stage) const;
  // Its checkpoint's absolute path; hf::Error naming the pipeline file when the pipeline has no such stage.
  std::filesystem::path checkpoint_of(const std::string& stage) const;
};

// PIPE/pipeline.yaml (PIPE a folder, or the file itself).
std::filesystem::path pipeline_file_path(const std::filesystem::path& pipe);
// Errors name the file: missing, not YAML, another format, a newer version, a stage without its keys.
PipelineFile read_pipeline_file(const std::filesystem::path& pipe);
// Written through a temp file and a rename into `dir`/pipeline.yaml.
void write_pipeline_file(const std::filesystem::path& dir, const PipelineFile& p);
// SHA-256 of pipeline.yaml's bytes: the pipeline's identity recorded in head.yaml.
std::string pipeline_sha256(const std::filesystem::path& pipe);

}  // namespace hf::pipeline
