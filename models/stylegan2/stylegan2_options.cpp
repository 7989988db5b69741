// The stylegan2 option list (spec §3.2-3.4; stylegan2-ada-pytorch train.py cfg_specs 'stylegan2' and 'paper256').
#include "models/stylegan2/stylegan2_options.h"

namespace hf::stylegan2 {

const OptionList<StyleGan2Options>& stylegan2_options() {
  static const OptionList<StyleGan2Options> list = [] {
    OptionList<StyleGan2Options> o;
    o.add_choice("conditioning", &StyleGan2Options::conditioning, {"zg", "none"},
                 "zg: G and the three Ds are conditioned on z_g; none: the un-conditioned ablation (no z_g inputs)");
    o.add("z_dim", &StyleGan2Options::z_dim, "size of the texture latent z_t").at_least(1);
    o.add("w_dim", &StyleGan2Options::w_dim, "size of w (and of the z_g embedding)").at_least(1);
    o.add("mapping_layers", &StyleGan2Options::mapping_layers, "FC layers of G's mapping network").at_least(1);
    o.add("d_mapping_layers", &StyleGan2Options::d_mapping_layers,
          "FC layers of each discriminator's conditioning mapping")
        .at_least(1);
    o.add("mapping_lr_multiplier", &StyleGan2Options::mapping_lr_multiplier,
          "learning-rate multiplier of the mapping networks' FC layers")
        .above(0);
    o.add("channel_base", &StyleGan2Options::channel_base, "channels at resolution r: min(channel_base / r, channel_max)")
        .at_least(4);
    o.add("channel_max", &StyleGan2Options::channel_max, "the widest layer").at_least(1);
    o.add("mbstd_group", &StyleGan2Options::mbstd_group, "minibatch-std group size (the batch must be a multiple)")
        .at_least(1);
    o.add("w_avg_beta", &StyleGan2Options::w_avg_beta, "decay of w_avg, the truncation centre").at_least(0).below(1);
    return o;
  }();
  return list;
}

}  // namespace hf::stylegan2
