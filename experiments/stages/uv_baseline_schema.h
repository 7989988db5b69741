// Stage `uv_baseline`: the UV-space StyleGAN2 baseline (paper §4, Table 1 "Baseline"; spec §8), making C and a UV
// position map jointly with one discriminator. Its config keys; the training code is uv_baseline_train.h.
#pragma once
#include "framework/io/config/config.h"

namespace hf::stages {

// model type `uv_baseline`: the stylegan2 options with conditioning fixed to none.
Schema uv_baseline_model_schema();
// The stage's own keys: res, model, then the StyleGAN2 stages' optim, loss.*, ema.kimg, train.epochs.
Schema uv_baseline_schema();

}  // namespace hf::stages
