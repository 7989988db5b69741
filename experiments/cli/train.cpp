// headforge train CONFIG [k=v ...]: validates the config (a config error exits 1 before anything starts), then
// --list-keys / --dry-run print to stdout, or run_training trains. --help lists the registered stages.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "experiments/cli/train_run.h"
#include "experiments/cli/verbs.h"
#include "experiments/stages/pipeline_run.h"
#include "experiments/stages/stages.h"
#include "framework/core/error.h"
#include "framework/io/config/training.h"
#include "framework/train/stage_registry.h"

namespace hf::cli {

namespace fs = std::filesystem;

namespace {

void run_train(const TrainCliOptions& o) {
  stages::register_all();
  if (stages::is_pipeline_config(o.config)) {
    HF_CHECK(!o.list_keys && !o.dry_run, "train ", o.config, ": --list-keys and --dry-run take one stage's config");
    const auto outcome = stages::run_pipeline(o.config, o.overrides, run_flags(o));
    if (outcome == stages::PipelineOutcome::finished) std::cout << fs::absolute(o.out).lexically_normal().string() << "\n";
    return;
  }
  HF_CHECK(!o.random_init, "--random-init: takes a pipeline config (configs/*/pipeline.yaml), not ", o.config);
  if (o.list_keys) {
    std::cout << format_key_table(Config::resolve_keys(o.config, o.overrides, training_schema()));
    return;
  }
  const Config cfg = load_training_config(o.config, o.overrides);
  if (o.dry_run) {
    std::cout << cfg.dump();
    return;
  }
  set_exit_code(run_training(cfg, o));
}

// "Stages:" and one line per registered stage: its name and its help.
std::string stage_list() {
  size_t width = 0;
  for (const train::Stage* s : train::StageRegistry::global().stages()) width = std::max(width, s->name.size());
  std::string text = "Stages:";
  for (const train::Stage* s : train::StageRegistry::global().stages())
    text += "\n  " + s->name + std::string(width - s->name.size() + 2, ' ') + s->help;
  return text;
}

}  // namespace

void register_train(CLI::App& app) {
  auto o = std::make_shared<TrainCliOptions>();
  CLI::App* sub = app.add_subcommand("train", "Train one stage from a YAML config (with dotted key=value overrides)");
  sub->add_option("config", o->config, "The stage's YAML config, e.g. configs/small/regression.yaml")->required();
  sub->add_option("overrides", o->overrides, "Overrides of config keys: train.steps=300 optim.lr=1e-3 ...");
  sub->add_flag("--dry-run", o->dry_run, "Validate and print the fully resolved config (YAML), touching no data");
  sub->add_flag("--list-keys", o->list_keys, "Print every key that applies to CONFIG: type, default, range, help");
  sub->add_option("--out", o->out, "Run directory (beats run.dir; default runs/<stage>/<NNNNN>-<name>/)");
  sub->add_option("--resume", o->resume, "Continue a run: 'auto' (the newest complete checkpoint of the run "
                                         "directory) or a checkpoint file");
  sub->add_option("--init", o->init, "Start a new run from another run's checkpoint weights (fine-tuning)");
  sub->add_flag("--random-init", o->random_init,
                "With a pipeline config: write every stage's checkpoint with freshly initialised weights, reading no "
                "data and training nothing (for timing and smoke tests; its heads say untrained: true)");
  sub->add_flag("--quiet", o->quiet, "No status line or progress logs on stderr");
  sub->add_option("--log-level", o->log_level, "Logging threshold on stderr")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  sub->footer(stage_list());
  sub->callback([o] { run_train(*o); });
}

}  // namespace hf::cli
