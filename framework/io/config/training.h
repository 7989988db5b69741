// Training configs: the root's `stage:` key picks a registered stage (kind "stage"), whose schema is the shared base
// keys every training config has plus the stage's own sections.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "framework/io/config/config.h"

namespace hf {

// data, run.seed, run.dir, run.name, train.steps, train.batch, train.checkpoint_every, train.keep_last.
Schema training_base_schema();
// The root schema of a training config: one typed section at the root, type key `stage`, kind "stage".
Schema training_schema();
// Registers stage `name` (kind "stage") as the base keys followed by stage_keys.
void register_stage(const std::string& name, const Schema& stage_keys, std::string help,
                    TypeRegistry& registry = TypeRegistry::global());
// Config::load with training_schema() and the global registry.
Config load_training_config(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

}  // namespace hf
