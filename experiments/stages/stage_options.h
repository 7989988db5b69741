// A validated stage config and the command line's run options -> the Trainer's options (train and pipeline share it).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "framework/io/config/config.h"
#include "framework/train/trainer.h"

namespace hf::stages {

struct RunFlags {
  std::filesystem::path out;  // --out ("" when not given; it beats run.dir)
  std::string resume;         // "", "auto" or a checkpoint file
  std::filesystem::path init;
  std::string log_level = "info";
  bool quiet = false;
  bool random_init = false;  // --random-init (a pipeline only): fresh weights, no data, no training
};

train::TrainerOptions stage_trainer_options(const Config& cfg, const RunFlags& flags);

// run.seed: every stage's weights, data order and noise streams derive from it.
inline uint64_t seed_of(const Config& cfg) { return static_cast<uint64_t>(cfg.get_int("run.seed")); }

}  // namespace hf::stages
