#include "framework/ops/pad.h"

#include <algorithm>

#include "framework/autograd/grad_mode.h"
#include "framework/ops/arith.h"
#include "framework/ops/index.h"
#include "framework/ops/shape.h"

namespace hf {

namespace {

const char* mode_name(PadMode m) {
  switch (m) {
    case PadMode::zeros: return "zeros";
    case PadMode::reflect: return "reflect";
    case PadMode::replicate: return "replicate";
  }
  return "?";
}

// Source positions along one dimension of size n padded by (before, after).
Tensor source_index(int64_t n, int64_t before, int64_t after, PadMode mode) {
  std::vector<int64_t> idx;
  idx.reserve(static_cast<size_t>(before + n + after));
  for (int64_t p = -before; p < n + after; ++p) {
    if (mode == PadMode::reflect) idx.push_back(p < 0 ? -p : (p >= n ? 2 * (n - 1) - p : p));
    else idx.push_back(std::clamp<int64_t>(p, 0, n - 1));
  }
  return Tensor::from_vector(idx, {static_cast<int64_t>(idx.size())});
}

}  // namespace

Tensor pad(const Tensor& x, const std::vector<int64_t>& pads, PadMode mode, double value) {
  HF_CHECK(x.defined(), "pad: undefined input");
  HF_CHECK(pads.size() % 2 == 0, "pad: pads must come in (before, after) pairs, got ", pads.size(), " values");
  const int64_t npairs = static_cast<int64_t>(pads.size() / 2);
  HF_CHECK(npairs <= x.dim(), "pad: ", npairs, " (before, after) pairs given for ", x.describe());
  HF_CHECK(mode == PadMode::zeros || value == 0.0, "pad: mode ", mode_name(mode), " takes no fill value (got ",
           value, ")");
  Shape out_shape = x.shape();
  for (int64_t k = 0; k < npairs; ++k) {
    const int64_t d = x.dim() - 1 - k, before = pads[2 * k], after = pads[2 * k + 1], n = x.shape()[d];
    HF_CHECK(before >= 0 && after >= 0, "pad: negative padding (", before, ", ", after, ") for dim ", d, " of ",
             x.describe());
    if (mode == PadMode::reflect)
      HF_CHECK(before < n && after < n, "pad: reflect padding (", before, ", ", after, ") of dim ", d,
               " must be smaller than its size ", n, " in ", x.describe());
    if (mode == PadMode::replicate)
      HF_CHECK(n > 0 || before + after == 0, "pad: replicate padding of the empty dim ", d, " of ", x.describe());
    out_shape[d] = n + before + after;
  }
  if (out_shape == x.shape()) return x;
  if (mode != PadMode::zeros) {
    Tensor y = x;
    for (int64_t k = 0; k < npairs; ++k) {
      const int64_t d = x.dim() - 1 - k, before = pads[2 * k], after = pads[2 * k + 1];
      if (before + after > 0) y = index_select(y, d, source_index(x.shape()[d], before, after, mode));
    }
    return y;
  }
  // Constant: x embedded in zeros (slice_backward, whose adjoint is slice), plus `value` off the interior.
  Tensor y = x;
  Shape cur = x.shape();
  for (int64_t k = 0; k < npairs; ++k) {
    const int64_t d = x.dim() - 1 - k, before = pads[2 * k], n = x.shape()[d];
    if (out_shape[d] == n) continue;
    cur[d] = out_shape[d];
    y = slice_backward(y, cur, d, before, before + n, 1);
  }
  if (value == 0.0) return y;
  HF_CHECK(is_floating(x.dtype()), "pad: a fill value needs a floating-point tensor, got ", x.describe());
  Tensor fill = Tensor::full(out_shape, value, x.dtype());
  {
    GradModeGuard no_grad(false);
    Tensor interior = fill;
    for (int64_t k = 0; k < npairs; ++k) {
      const int64_t d = x.dim() - 1 - k, before = pads[2 * k];
      interior = slice(interior, d, before, before + x.shape()[d]);
    }
    interior.zero_();
  }
  return add(y, fill);
}

}  // namespace hf
