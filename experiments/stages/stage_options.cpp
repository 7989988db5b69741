#include "experiments/stages/stage_options.h"

#include <algorithm>

namespace hf::stages {

train::TrainerOptions stage_trainer_options(const Config& cfg, const RunFlags& flags) {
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
  t.out = flags.out;
  t.config_dir = cfg.get_path("run.dir");
  t.resume = flags.resume;
  t.init = flags.init;
  t.log_level = train::parse_log_level(flags.log_level);
  t.quiet = flags.quiet;
  return t;
}

}  // namespace hf::stages
