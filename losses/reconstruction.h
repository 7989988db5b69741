// Reconstruction losses (mean absolute and mean squared error), as torch's F.l1_loss / F.mse_loss with
// reduction "mean": the geometry VAE's L1_rec (Aliari et al. 2023; spec §2.2) and the image translators' L1 terms.
#pragma once
#include "framework/core/tensor.h"

namespace hf::losses {

// mean |prediction - target| over every element; same shapes (no broadcasting: a mismatch is an error).
Tensor l1_loss(const Tensor& prediction, const Tensor& target);
// mean (prediction - target)^2 over every element.
Tensor l2_loss(const Tensor& prediction, const Tensor& target);

}  // namespace hf::losses
