// The training itself: the config and the command line become TrainerOptions, the stage's trainer runs.
// stdout gets one line, the run directory; logs and progress go to stderr and the run's log.txt.
#include "experiments/cli/train_run.h"

#include <iostream>

#include "experiments/stages/stage_options.h"
#include "framework/train/stage_registry.h"

namespace hf::cli {

stages::RunFlags run_flags(const TrainCliOptions& opts) {
  return {.out = opts.out, .resume = opts.resume, .init = opts.init, .log_level = opts.log_level, .quiet = opts.quiet,
          .random_init = opts.random_init};
}

int run_training(const Config& cfg, const TrainCliOptions& opts) {
  const auto trainer =
      train::StageRegistry::global().at(cfg.type_of("")).create(cfg, stages::stage_trainer_options(cfg, run_flags(opts)));
  trainer->run();
  if (opts.print_run_dir) std::cout << trainer->run_dir().root().string() << "\n";
  return 0;
}

}  // namespace hf::cli
