// Stage `pipeline` (paper §3, Fig. 2; issue 14): one config naming each stage's config, trained in order — F, G,
// G_A, G_C, G_Es, G_En, then the super-resolution networks (stage superres, any number; their levels:
// models/pipeline/superres_levels.h) — each in its own run folder PIPE/<name>/ (<name> the stage config's file stem), then
// PIPE/pipeline.yaml (models/pipeline/pipeline_file.h) naming every final checkpoint. The texture stage is given
// geometry=PIPE/<geometry stage>/checkpoints/latest.h5. Overrides: `key=value` applies to every stage whose config
// has the key (an error when none has it), `<name>.key=value` to that stage only. `--resume auto` continues the
// first unfinished stage (finished ones are kept as they are). `--random-init` trains nothing and reads no data: each
// stage's checkpoint (step 0) holds freshly initialised weights (Stage::untrained) and pipeline.yaml says untrained.
//   stage: pipeline
//   stages: [geometry.yaml, texture.yaml, skin_tone.yaml, reflectance.yaml, specular.yaml, displacement.yaml,
//            superres_colour.yaml, superres_data.yaml]
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/stages/stage_options.h"

namespace hf::stages {

// Whether `config`'s root says `stage: pipeline` (a pipeline config is one file, without defaults:).
bool is_pipeline_config(const std::filesystem::path& config);

struct PipelineStageConfig {
  std::string name;               // the run folder's name
  std::filesystem::path config;   // the stage's config file
  std::vector<std::string> overrides;  // those that apply to it, in command-line order
  std::string stage;              // the stage type it trains
};

// The pipeline config read and checked (every stage config validated with its overrides), without training.
// `out` is PIPE (the texture stage's geometry key points into it).
std::vector<PipelineStageConfig> plan_pipeline(const std::filesystem::path& config,
                                               const std::vector<std::string>& overrides,
                                               const std::filesystem::path& out);

enum class PipelineOutcome { finished, interrupted };

// Trains the plan into flags.out (required) and writes pipeline.yaml when every stage has finished.
PipelineOutcome run_pipeline(const std::filesystem::path& config, const std::vector<std::string>& overrides,
                             const RunFlags& flags);

}  // namespace hf::stages
