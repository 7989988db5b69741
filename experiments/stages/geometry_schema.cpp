// Config keys of stage `geometry` and of its model type `part_vae` (spec §2.2; issue 6).
#include "experiments/stages/geometry_schema.h"

#include "experiments/stages/epochs.h"
#include "models/mesh_vae/part_vae.h"

namespace hf::stages {

Schema part_vae_schema() { return mesh_vae::part_vae_options().schema(); }

Schema geometry_schema() {
  Schema s;
  s.add(TypedSection{.key = "model", .kind = "model", .default_type = "part_vae", .help = "the geometry VAE"});
  s.add(TypedSection{.key = "optim", .kind = "optim", .default_type = "adam", .help = "the optimiser"});
  s.add(KeySpec::number("schedule.lr_decay", 0.99, "the learning rate is multiplied by this every epoch")
            .above(0)
            .at_most(1));
  s.add(KeySpec::number("loss.kl_weight", 1e-3, "beta: weight of the KL term").at_least(0));
  s.add(KeySpec::number("loss.control_weight", 1e-4, "C at epoch 0: weight of the part-control loss").at_least(0));
  s.add(KeySpec::number("loss.control_growth", 1.1, "C is multiplied by this every epoch").above(0));
  s.add(KeySpec::number("loss.control_range", 10.0, "the part-control loss draws a part's latent from U(-r, r)")
            .above(0));
  s.add(train_epochs_key());
  return s;
}

}  // namespace hf::stages
