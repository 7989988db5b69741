// KL(N(mu, sigma^2) || N(0, I)), summed over latent dimensions, averaged over the batch (spec §2.2).
#include "losses/kl.h"

#include "framework/core/error.h"
#include "framework/ops/arith.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/reduce.h"

namespace hf::losses {

Tensor kl_divergence(const Tensor& mu, const Tensor& logvar) {
  HF_CHECK(mu.defined() && logvar.defined(), "kl_divergence: undefined mu or logvar");
  HF_CHECK(mu.dim() == 2 && mu.shape() == logvar.shape() && mu.size(0) > 0, "kl_divergence: mu ", mu.describe(),
           " and logvar ", logvar.describe(), " must both be [B, D] with B > 0");
  const Tensor per_sample = sum(1.0 + logvar - square(mu) - exp(logvar), {1}) * -0.5;
  return mean(per_sample);
}

}  // namespace hf::losses
