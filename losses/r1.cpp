// R1 by double backward (spec §3.5-3.6; stylegan2-ada-pytorch training/loss.py, loss_Dr1).
#include "losses/r1.h"

#include "framework/core/error.h"
#include "framework/ops/ops.h"

namespace hf::losses {

Tensor r1_penalty(const std::function<Tensor(const Tensor&)>& discriminator, const Tensor& reals) {
  HF_CHECK(reals.defined() && reals.dim() >= 2, "r1_penalty: reals ", reals.describe(), " should be [N, ...]");
  Tensor x = reals.contiguous_copy();
  x.set_requires_grad(true);
  const Tensor logits = discriminator(x);
  const Tensor g = grad({sum(logits)}, {x}, {}, true)[0];
  std::vector<int64_t> axes;
  for (int64_t a = 1; a < g.dim(); ++a) axes.push_back(a);
  return sum(square(g), axes);
}

}  // namespace hf::losses
