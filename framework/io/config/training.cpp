// The keys every training config has, and the stage registry behind the root's `stage:` key.
#include "framework/io/config/training.h"

namespace hf {

Schema training_base_schema() {
  Schema s;
  s.add(KeySpec::path("data", "", "the dataset file (empty for stages that make their own data)"));
  s.add(KeySpec::integer("run.seed", 0, "seed of every random stream of the run").at_least(0));
  s.add(KeySpec::path("run.dir", "", "run directory (empty: runs/<stage>/<NNNNN>-<name>/; --out overrides)"));
  s.add(KeySpec::string("run.name", std::nullopt, "name of the run, part of its directory's name").stem_default());
  s.add(KeySpec::integer("train.steps", std::nullopt, "number of optimiser steps").at_least(1));
  s.add(KeySpec::integer("train.batch", std::nullopt, "examples per step").at_least(1));
  s.add(KeySpec::integer("train.checkpoint_every", 0, "steps between checkpoints (0: only the final one)").at_least(0));
  s.add(KeySpec::integer("train.keep_last", 3, "how many of the newest checkpoints are kept").at_least(1));
  return s;
}

Schema training_schema() {
  Schema s;
  s.add(TypedSection{.key = "", .kind = "stage", .type_key = "stage", .help = "the stage this config trains"});
  return s;
}

void register_stage(const std::string& name, const Schema& stage_keys, std::string help, TypeRegistry& registry) {
  Schema s = training_base_schema();
  s.add(stage_keys);
  registry.add("stage", name, std::move(s), std::move(help));
}

Config load_training_config(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return Config::load(file, overrides, training_schema(), TypeRegistry::global());
}

}  // namespace hf
