// pix2pixHD / SPADE's discriminator feature-matching loss (spec §4.3; NVlabs/SPADE models/pix2pix_model.py
// compute_generator_loss): L1 between the fake's and the (detached) real's features of every layer but the logits,
// summed over layers and scales and divided by the number of scales.
#pragma once
#include <vector>

#include "framework/core/tensor.h"

namespace hf::losses {

// fake[scale][layer], real[scale][layer] of the same shapes; the real features get no gradient.
Tensor feature_matching_loss(const std::vector<std::vector<Tensor>>& fake,
                             const std::vector<std::vector<Tensor>>& real);

}  // namespace hf::losses
