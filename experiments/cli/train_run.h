// The boundary between `headforge train` (parsing, config validation, --dry-run, --list-keys) and the training
// itself: train.cpp calls run_training with a validated config; train_run.cpp implements it.
#pragma once
#include <string>
#include <vector>

#include "framework/io/config/config.h"
#include "experiments/stages/stage_options.h"

namespace hf::cli {

struct TrainCliOptions {
  std::string config;                  // the CONFIG argument, as given
  std::vector<std::string> overrides;  // "dotted.key=value", in command-line order
  bool dry_run = false;                // validate and print the resolved config only
  bool list_keys = false;              // print the keys that apply to CONFIG only
  std::string out;                     // --out DIR ("" when not given; it beats run.dir)
  std::string resume;                  // --resume: "" (a new run), "auto" or a checkpoint path
  std::string init;                    // --init CKPT: a new run starting from another run's weights
  bool quiet = false;                  // no status line or progress logs on stderr
  std::string log_level = "info";      // trace|debug|info|warn|error|off
  bool random_init = false;            // --random-init: a pipeline's stages untrained, no data
  bool print_run_dir = true;           // the run directory on stdout at the end (the train verb's output)
};

// The run options of the command line, as the stages take them.
stages::RunFlags run_flags(const TrainCliOptions& opts);

// Trains the stage cfg names (cfg.type_of("")); returns the process's exit code (0 ok, 1 failure).
int run_training(const Config& cfg, const TrainCliOptions& opts);

}  // namespace hf::cli
