// Placeholder for the training loop (issue 4's trainer replaces this file): says so and fails.
#include "experiments/cli/train_run.h"

#include <iostream>

namespace hf::cli {

int run_training(const Config& cfg, const TrainCliOptions& opts) {
  std::cerr << "headforge: error: training is not available yet\n";
  return 1;
}

}  // namespace hf::cli
