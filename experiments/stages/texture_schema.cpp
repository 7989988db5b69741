// Config keys of stage `texture` and of its model type `stylegan2` (spec §3.5, §3.8; issue 11).
#include "experiments/stages/texture_schema.h"

#include "experiments/stages/epochs.h"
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
  s.add(TypedSection{.key = "optim", .kind = "optim", .default_type = "adam",
                     .help = "the settings of the four Adams (G, D_M, D_H, D_MH)"});
  s.add(KeySpec::number("loss.r1_gamma", 10.0, "R1 weight gamma (each discriminator's penalty is gamma/2 |grad|^2)")
            .at_least(0));
  s.add(KeySpec::integer("loss.r1_interval", 16, "lazy R1: on discriminator steps 0, k, 2k, ... with gain k")
            .at_least(1));
  s.add(KeySpec::number("loss.pl_weight", 2.0, "path-length weight (0: off)").at_least(0));
  s.add(KeySpec::integer("loss.pl_interval", 4, "lazy path length: on generator steps 0, k, 2k, ... with gain k")
            .at_least(1));
  s.add(KeySpec::integer("loss.pl_batch_shrink", 2, "the path-length term runs on batch / this").at_least(1));
  s.add(KeySpec::number("loss.pl_decay", 0.01, "decay of the path-length running mean").at_least(0).at_most(1));
  s.add(KeySpec::number("loss.style_mixing", 0.9, "style-mixing probability").at_least(0).at_most(1));
  s.add(KeySpec::number("ema.kimg", 10.0, "half-life of G_ema in thousands of images").above(0));
  s.add(train_epochs_key());
  return s;
}

}  // namespace hf::stages
