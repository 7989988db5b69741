// The KL divergence of a diagonal Gaussian posterior N(mu, exp(logvar)) from N(0, I) (Kingma & Welling 2014), as
// Aliari et al. 2023 use it (spec §2.2): the batch mean of -1/2 sum_j (1 + logvar_j - mu_j^2 - exp(logvar_j)).
#pragma once
#include "framework/core/tensor.h"

namespace hf::losses {

// mu, logvar: [B, D] (same shape) -> a 0-d tensor: the per-sample sum over D, averaged over B.
Tensor kl_divergence(const Tensor& mu, const Tensor& logvar);

}  // namespace hf::losses
