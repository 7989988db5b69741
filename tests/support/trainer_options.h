// The TrainerOptions a stage test runs with: the config's own step and checkpoint keys, a quiet run in `out`
// without signal handlers.
#pragma once
#include <filesystem>
#include <string>

#include "framework/io/config/config.h"
#include "framework/train/trainer.h"

namespace hf::test {

inline train::TrainerOptions stage_options(const Config& cfg, const std::string& stage,
                                           const std::filesystem::path& out) {
  train::TrainerOptions t;
  t.stage = stage;
  t.name = "test";
  t.model_type = cfg.type_of("model");
  t.config_yaml = cfg.dump();
  t.steps = cfg.get_int("train.steps");
  t.checkpoint_every = cfg.get_int("train.checkpoint_every");
  t.keep_last = cfg.get_int("train.keep_last");
  t.out = out;
  t.quiet = true;
  t.handle_signals = false;
  return t;
}

}  // namespace hf::test
