// The training itself: the config and the command line become TrainerOptions, the stage's trainer runs.
// stdout gets one line, the run directory; logs and progress go to stderr and the run's log.txt.
#include "experiments/cli/train_run.h"

#include <algorithm>
#include <iostream>

#include "experiments/stages/geometry_train.h"
#include "experiments/stages/regression_train.h"
#include "framework/core/error.h"
#include "framework/train/trainer.h"

namespace hf::cli {

namespace {

train::TrainerOptions trainer_options(const Config& cfg, const TrainCliOptions& o) {
  train::TrainerOptions t;
  t.stage = cfg.type_of("");
  t.name = cfg.get_string("run.name");
  t.model_type = cfg.type_of("model");
  t.config_yaml = cfg.dump();
  t.steps = cfg.get_int("train.steps");
  t.checkpoint_every = cfg.get_int("train.checkpoint_every");
  t.keep_last = cfg.get_int("train.keep_last");
  // About twenty ticks a run, at most every 100 steps.
  t.tick_every = std::clamp<int64_t>(t.steps / 20, 1, 100);
  t.out = o.out;
  t.config_dir = cfg.get_path("run.dir");
  t.resume = o.resume;
  t.init = o.init;
  t.log_level = train::parse_log_level(o.log_level);
  t.quiet = o.quiet;
  return t;
}

}  // namespace

int run_training(const Config& cfg, const TrainCliOptions& opts) {
  const std::string stage = cfg.type_of("");
  train::TrainerOptions t = trainer_options(cfg, opts);
  if (stage == "regression") {
    stages::RegressionTrainer trainer(cfg, std::move(t));
    trainer.run();
    if (opts.print_run_dir) std::cout << trainer.run_dir().root().string() << "\n";
    return 0;
  }
  if (stage == "geometry") {
    auto trainer = stages::GeometryTrainer::create(cfg, std::move(t));
    trainer->run();
    if (opts.print_run_dir) std::cout << trainer->run_dir().root().string() << "\n";
    return 0;
  }
  HF_FAIL("train: stage '", stage, "' has no training code yet (its issue has not landed)");
}

}  // namespace hf::cli
