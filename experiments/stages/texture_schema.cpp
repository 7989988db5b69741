// Config keys of stage `texture` and of its model type `stylegan2` (spec §3.5, §3.8; issue 11).
#include "experiments/stages/texture_schema.h"

#include "experiments/stages/stylegan2_train.h"
#include "models/stylegan2/stylegan2_options.h"

namespace hf::stages {

Schema stylegan2_schema() { return stylegan2::stylegan2_options().schema(); }

Schema texture_schema() {
  Schema s;
  s.add(KeySpec::path("geometry", "",
                      "the geometry model F (a checkpoint of stage geometry) whose encoder means are the real "
                      "subjects' z_g; required unless model.conditioning is none"));
  s.add(KeySpec::integer("res", 64, "map resolution R: the stage reads /maps/<R>/M and /maps/<R>/H").at_least(8));
  s.add(TypedSection{.key = "model", .kind = "model", .default_type = "stylegan2", .help = "G and its discriminators"});
  add_stylegan2_training_keys(s, "the settings of the four Adams (G, D_M, D_H, D_MH)");
  return s;
}

}  // namespace hf::stages
