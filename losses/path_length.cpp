// Path-length regularisation (spec §3.5; stylegan2-ada-pytorch training/loss.py, loss_Gpl).
#include "losses/path_length.h"

#include <cmath>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/ops/ops.h"

namespace hf::losses {

PathLength path_length_penalty(const std::function<Tensor(const Tensor&)>& synthesis, const Tensor& ws,
                               double running_mean, double decay, Generator& gen) {
  HF_CHECK(ws.defined() && ws.dim() == 3 && ws.requires_grad(), "path_length_penalty: ws ", ws.describe(),
           " should be [N, num_ws, w_dim] and require grad");
  const Tensor img = synthesis(ws);
  HF_CHECK(img.dim() == 4, "path_length_penalty: synthesis gave ", img.describe(), ", not [N, C, H, W]");
  const Tensor y = Tensor::randn(img.shape(), gen, img.dtype()) *
                   (1.0 / std::sqrt(static_cast<double>(img.size(2) * img.size(3))));
  const Tensor g = grad({sum(img * y)}, {ws}, {}, true)[0];
  PathLength out;
  out.lengths = sqrt(mean(sum(square(g), {2}), {1}));
  {
    NoGradGuard no_grad;
    const double m = mean(out.lengths.detach()).item();
    out.mean = running_mean + (m - running_mean) * decay;
  }
  out.penalty = square(out.lengths - out.mean);
  return out;
}

}  // namespace hf::losses
