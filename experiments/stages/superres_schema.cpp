// Config keys of stage superres (spec §7.2; issue 13).
#include "experiments/stages/superres_schema.h"

#include "experiments/stages/epochs.h"
#include "models/superres/rrdbnet.h"
#include "models/superres/srvgg.h"
#include "models/superres/unet_discriminator.h"

namespace hf::stages {

Schema rrdbnet_schema() { return superres::rrdbnet_options().schema(); }
Schema srvgg_schema() { return superres::srvgg_options().schema(); }
Schema unet_sn_schema() { return superres::unet_discriminator_options().schema(); }

Schema superres_schema() {
  Schema s;
  s.add(KeySpec::integer("res", 64, "R: the high-resolution maps, /maps/<R>/ of the dataset").at_least(8));
  s.add(KeySpec::integer("scale", 4, "2 or 4: inputs are R / scale (from /maps/<R/scale>/ when the dataset has them, "
                                     "else degraded by the stage); sets model.scale unless that is given")
            .at_least(2)
            .at_most(4));
  s.add(KeyCheck{"scale", [](const Config& c) -> std::optional<std::string> {
                   const int64_t v = c.get_int("scale");
                   if (v != 2 && v != 4) return "scale must be 2 or 4, got " + std::to_string(v);
                   if (c.get_int("res") % v != 0) return "res " + std::to_string(c.get_int("res")) +
                                                         " is not a multiple of scale " + std::to_string(v);
                   return std::nullopt;
                 }});
  s.add(KeySpec::string_list("maps", std::vector<std::string>{"C"},
                             "the maps one network trains on, each an example: all must have the same channel count "
                             "(C, A for 3 channels; S, displacement or H for 1)")
            .items_at_least(1));
  s.add(KeySpec::integer("patch", 0, "side of the random high-resolution training crops (0: whole maps); a multiple "
                                     "of 8 x scale with the GAN term")
            .at_least(0));
  s.add(KeySpec::number("degradation.blur", 0.0, "sigma (high-resolution texels) of a Gaussian blur before the "
                                                 "bicubic shrink (0: none)")
            .at_least(0));
  s.add(KeySpec::number("degradation.noise", 0.0, "std of Gaussian noise added to the inputs each batch, in network "
                                                  "values (0: none)")
            .at_least(0));
  s.add(TypedSection{.key = "model", .kind = "model", .default_type = "rrdbnet", .help = "the generator"});
  s.add(TypedSection{.key = "discriminator", .kind = "discriminator", .default_type = "unet_sn",
                     .help = "the discriminator of the GAN term (used only when loss.gan_weight > 0)"});
  s.add(TypedSection{.key = "optim", .kind = "optim", .default_type = "adam",
                     .help = "the optimiser of G and of D (Real-ESRGAN: lr 1e-4, betas 0.9 and 0.99)"});
  s.add(KeySpec::number("loss.l1_weight", 1.0, "weight of the mean absolute error to the target").at_least(0));
  s.add(KeySpec::number("loss.gan_weight", 0.0, "weight of the vanilla GAN term (Real-ESRGAN: 0.1; 0: L1 only, no D, "
                                                "as Real-ESRNet)")
            .at_least(0));
  s.add(KeySpec::number("loss.perceptual_weight", 0.0,
                        "weight of the VGG19 perceptual term (Real-ESRGAN: 1; 0: none); > 0 needs loss.perceptual_vgg19")
            .at_least(0));
  s.add(KeySpec::path("loss.perceptual_vgg19", "",
                      "the VGG19 weights of the perceptual term: torchvision's vgg19-dcbb9e9d.pth converted by "
                      "scripts/convert_weights.py --kind vgg19"));
  s.add(KeySpec::number("ema.decay", 0.999, "EMA of G: ema = decay ema + (1 - decay) G after every step")
            .at_least(0)
            .at_most(1));
  s.add(KeySpec::int_list("schedule.milestones", std::vector<int64_t>{},
                          "MultiStepLR: steps at which the learning rate is multiplied by gamma (ascending)"));
  s.add(KeySpec::number("schedule.gamma", 0.5, "MultiStepLR's factor").above(0).at_most(1));
  s.add(train_epochs_key());
  return s;
}

}  // namespace hf::stages
