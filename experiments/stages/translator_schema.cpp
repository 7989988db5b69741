// Config keys of the translator stages (spec §4.4-4.5, §5, §6.2, §10.10, §10.13-10.17; issue 12).
#include "experiments/stages/translator_schema.h"

#include "experiments/stages/epochs.h"

#include "models/pix2pix/patch_discriminator.h"
#include "models/pix2pix/unet.h"

namespace hf::stages {

const std::vector<std::string>& translator_stages() {
  static const std::vector<std::string> s{"skin_tone", "reflectance", "specular", "displacement"};
  return s;
}

Schema unet_schema() { return pix2pix::unet_options().schema(); }
Schema multiscale_patch_schema() { return pix2pix::patch_discriminator_options().schema(); }

Schema translator_schema(const std::string& stage) {
  Schema s;
  s.add(KeySpec::integer("res", 64, "the map resolution R read from /maps/<R>/ of the dataset").at_least(4));
  s.add(TypedSection{.key = "model", .kind = "model", .default_type = "unet", .help = "the generator"});
  s.add(TypedSection{.key = "discriminator", .kind = "discriminator", .default_type = "multiscale_patch",
                     .help = "the discriminator (SPADE's multi-scale PatchGAN)"});
  s.add(TypedSection{.key = "optim", .kind = "optim", .default_type = "adam",
                     .help = "the optimiser of G and of D (one each, the same settings)"});
  s.add(KeySpec::one_of("loss.gan_mode", {"hinge", "ls"}, "hinge", "adversarial loss (SPADE's hinge, or LSGAN)"));
  s.add(KeySpec::number("loss.l2_weight", 100.0, "lambda_2: weight of the mean squared error to the target")
            .at_least(0));
  s.add(KeySpec::number("loss.feat_weight", 10.0, "lambda_feat: weight of discriminator feature matching")
            .at_least(0));
  s.add(KeySpec::integer("schedule.step_epochs", 60, "StepLR: the learning rate is multiplied by gamma every this "
                                                     "many epochs")
            .at_least(1));
  s.add(KeySpec::number("schedule.gamma", 0.1, "StepLR's factor").above(0).at_most(1));
  s.add(train_epochs_key());
  if (stage == "skin_tone") {
    s.add(KeySpec::float_list("alpha.range", std::vector<double>{0.25, 3.0},
                              "[lo, hi]: alpha is fed as a constant plane mapped linearly from [lo, hi] to [-1, 1]")
              .items_at_least(2));
    s.add(KeySpec::float_list("alpha.held_out", std::vector<double>{},
                              "values of /alphas left out of training (the held-out interpolation figure)"));
  }
  if (stage == "displacement")
    s.add(KeySpec::integer("patch", 0, "side of the random training crops (0: whole maps); a multiple of 2^depth")
              .at_least(0));
  return s;
}

}  // namespace hf::stages
