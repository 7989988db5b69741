// The trainable stages: what a training config's `stage:` selects, what `headforge train --help` lists, and the
// trainer that runs it. Each stage registers itself from its own .cpp with a static StageRegistrar, so a new stage
// touches no central file (the stages' library is linked whole so that no registrar is dropped).
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framework/io/config/config.h"
#include "framework/train/trainer.h"

namespace hf::train {

// A stage's model with freshly initialised weights and no data (`train --random-init`): what its checkpoints hold as
// the model and, when the stage keeps one, the EMA copy (null otherwise).
struct UntrainedModel {
  std::shared_ptr<Module> model, ema;
};

struct Stage {
  std::string name;  // the `stage:` value; runs/<name>/...
  std::string help;  // one line: `train --help` and the `stage` key's types
  // The stage's own config keys; register_stage adds the keys every training config has.
  std::function<Schema()> keys;
  // The component types its typed sections use (model/mlp, optim/adam, ...).
  std::function<void(TypeRegistry&)> register_components;
  // The trainer of a resolved config (a stage may change the options: train.epochs -> steps).
  std::function<std::unique_ptr<Trainer>(const Config&, TrainerOptions)> create;
  // The untrained model of a resolved config, without reading its dataset; empty when the stage has none.
  std::function<UntrainedModel(const Config&)> untrained;

  // The components, then kind "stage" `name` (the base keys followed by keys()).
  void register_types(TypeRegistry& registry) const;
};

class StageRegistry {
 public:
  static StageRegistry& global();
  // Throws hf::Error when a stage of that name is registered already.
  void add(Stage stage);
  // Throws hf::Error naming the registered stages when there is none of that name.
  const Stage& at(const std::string& name) const;
  std::vector<const Stage*> stages() const;  // sorted by name
  // Every stage's types (Stage::register_types), into a config type registry.
  void register_types(TypeRegistry& registry) const;

 private:
  std::map<std::string, Stage> stages_;
};

// Stage::create for a trainer constructed as T(cfg, options).
template <typename T>
std::unique_ptr<Trainer> make_trainer(const Config& cfg, TrainerOptions options) {
  return std::make_unique<T>(cfg, std::move(options));
}

// A static object in a stage's .cpp: adds the stage to StageRegistry::global() before main runs.
struct StageRegistrar {
  explicit StageRegistrar(Stage stage);
};

}  // namespace hf::train
