// The non-saturating logistic GAN loss (Goodfellow et al. 2014; StyleGAN2 as in stylegan2-ada-pytorch
// training/loss.py; spec §3.5), used by the texture generator G and its three discriminators (paper §3.2).
#pragma once
#include "framework/core/tensor.h"

namespace hf::losses {

// G: mean softplus(-D(G(z))).
Tensor nonsaturating_generator_loss(const Tensor& fake_logits);
// D: mean softplus(D(G(z))) + mean softplus(-D(x)).
Tensor nonsaturating_discriminator_loss(const Tensor& fake_logits, const Tensor& real_logits);

}  // namespace hf::losses
