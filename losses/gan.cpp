// Non-saturating logistic loss (spec §3.5; stylegan2-ada-pytorch training/loss.py StyleGAN2Loss).
#include "losses/gan.h"

#include "framework/ops/ops.h"

namespace hf::losses {

Tensor nonsaturating_generator_loss(const Tensor& fake_logits) { return mean(softplus(-fake_logits)); }

Tensor nonsaturating_discriminator_loss(const Tensor& fake_logits, const Tensor& real_logits) {
  return mean(softplus(fake_logits)) + mean(softplus(-real_logits));
}

}  // namespace hf::losses
