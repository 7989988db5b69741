// Config keys of stage `uv_baseline` and of its model type (spec §8; the texture stage's recipe, spec §3.5).
#include "experiments/stages/uv_baseline_schema.h"

#include "experiments/stages/stylegan2_train.h"
#include "models/stylegan2/stylegan2_options.h"

namespace hf::stages {

Schema uv_baseline_model_schema() {
  Schema s;
  const Schema base = stylegan2::stylegan2_options().schema();
  for (Schema::Entry e : base.entries()) {
    if (auto* k = std::get_if<KeySpec>(&e); k && k->key == "conditioning") {
      k->choices = {"none"};
      k->default_value = "none";
      k->help = "none: the baseline is unconditional (spec §8)";
    }
    std::visit([&](auto& x) { s.add(x); }, e);
  }
  return s;
}

Schema uv_baseline_schema() {
  Schema s;
  s.add(KeySpec::integer("res", 64, "map resolution R: the stage reads /maps/<R>/C and rasterises /vertices at R")
            .at_least(8));
  s.add(TypedSection{.key = "model", .kind = "model", .default_type = "uv_baseline",
                     .help = "G (C and the position map, 6 channels) and its one discriminator"});
  add_stylegan2_training_keys(s, "the settings of the two Adams (G, D)");
  return s;
}

}  // namespace hf::stages
