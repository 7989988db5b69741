// Minibatch standard deviation (paper §3.2; stylegan2-ada-pytorch training/networks.py MinibatchStdLayer.forward).
#include "models/stylegan2/minibatch_std.h"

#include <algorithm>

#include "framework/core/error.h"
#include "framework/ops/ops.h"

namespace hf::stylegan2 {

Tensor minibatch_std(const Tensor& x, int64_t group_size, int64_t num_channels) {
  HF_CHECK(x.dim() == 4, "minibatch_std: input ", x.describe(), " should be [N, C, H, W]");
  const int64_t N = x.size(0), C = x.size(1), H = x.size(2), W = x.size(3);
  const int64_t G = std::min(group_size, N), F = num_channels;
  HF_CHECK(G >= 1 && N % G == 0, "minibatch_std: batch ", N, " is not a multiple of the group size ", G);
  HF_CHECK(F >= 1 && C % F == 0, "minibatch_std: ", C, " channels are not a multiple of ", F);
  const int64_t n = N / G;
  Tensor y = reshape(contiguous(x), {G, n, F, C / F, H, W});
  y = y - mean(y, {0}, true);
  y = sqrt(mean(square(y), {0}) + 1e-8);  // [n, F, c, H, W]
  y = mean(y, {2, 3, 4});                 // [n, F]
  y = expand(reshape(y, {1, n, F, 1, 1}), {G, n, F, H, W});
  y = reshape(contiguous(y), {N, F, H, W});
  return concat({x, y}, 1);
}

}  // namespace hf::stylegan2
