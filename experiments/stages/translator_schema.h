// Stages `skin_tone` (G_A), `reflectance` (G_C), `specular` (G_Es) and `displacement` (G_En): the translators of
// paper §3.3-3.4 (spec §4-6), trained on a prepared dataset's maps. Their config keys; the training code is
// translator_train.h, the examples translator_data.h.
#pragma once
#include <string>
#include <vector>

#include "framework/io/config/config.h"

namespace hf::stages {

// The four translator stages, in pipeline order.
const std::vector<std::string>& translator_stages();

// model type `unet` and discriminator type `multiscale_patch`.
Schema unet_schema();
Schema multiscale_patch_schema();
// The keys of one translator stage: res, model, discriminator, optim (adam), loss.*, schedule.*, train.epochs, and
// per stage alpha.* (skin_tone) or patch (displacement).
Schema translator_schema(const std::string& stage);

}  // namespace hf::stages
