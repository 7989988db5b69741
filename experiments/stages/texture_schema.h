// Stage `texture`: the texture generator G (paper §3.2; spec §3; issue 11), a geometry-conditioned StyleGAN2 making
// the melanin/hemoglobin map M and the detail map H, with the discriminators D_M, D_H and D_MH. Its config keys;
// the training code is texture_train.h.
#pragma once
#include "framework/io/config/config.h"

namespace hf::stages {

// model type `stylegan2`: conditioning, z_dim, w_dim, mapping_layers, d_mapping_layers, mapping_lr_multiplier,
// channel_base, channel_max, mbstd_group, w_avg_beta.
Schema stylegan2_schema();
// The stage's own keys: geometry, res, model, optim (adam), loss.*, ema.kimg, train.epochs.
Schema texture_schema();

}  // namespace hf::stages
