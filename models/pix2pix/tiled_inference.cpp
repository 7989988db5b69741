// Overlapping tiles with Hann cross-fading (paper §3.4; spec §6.2).
#include "models/pix2pix/tiled_inference.h"

#include <algorithm>
#include <cmath>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/ops/shape.h"

namespace hf::pix2pix {

std::vector<int64_t> tile_starts(int64_t size, int64_t tile, int64_t overlap) {
  HF_CHECK(tile > 0 && overlap >= 0 && overlap < tile, "tiled inference: tile ", tile, " and overlap ", overlap,
           " must satisfy 0 <= overlap < tile");
  if (size <= tile) return {0};
  std::vector<int64_t> s;
  for (int64_t o = 0; o + tile < size; o += tile - overlap) s.push_back(o);
  s.push_back(size - tile);
  return s;
}

namespace {

// The 1-D window of a tile at `start` among `starts`: a Hann rise over `overlap` pixels at each side that meets a
// neighbour (inside the image), 1 elsewhere.
std::vector<double> window(int64_t start, int64_t tile, int64_t overlap, int64_t size, int64_t first, int64_t last) {
  std::vector<double> w(static_cast<size_t>(tile), 1.0);
  const double pi = std::acos(-1.0);
  for (int64_t i = 0; i < overlap; ++i) {
    const double ramp = 0.5 - 0.5 * std::cos(pi * (static_cast<double>(i) + 0.5) / static_cast<double>(overlap));
    if (start != first) w[static_cast<size_t>(i)] = std::min(w[static_cast<size_t>(i)], ramp);
    if (start != last && start + tile < size) w[static_cast<size_t>(tile - 1 - i)] =
        std::min(w[static_cast<size_t>(tile - 1 - i)], ramp);
  }
  return w;
}

}  // namespace

Tensor tiled_apply(const Tensor& x, int64_t tile, int64_t overlap, const std::function<Tensor(const Tensor&)>& f) {
  HF_CHECK(x.defined() && x.dim() == 4, "tiled inference: input ", x.describe(), " should be [N, C, H, W]");
  NoGradGuard ng;
  const int64_t N = x.size(0), H = x.size(2), W = x.size(3);
  if (H <= tile && W <= tile) return to_dtype(f(x), DType::f32).contiguous_copy();
  HF_CHECK(H >= tile && W >= tile, "tiled inference: input ", x.describe(), " is smaller than the tile ", tile,
           " along one axis only; use a tile of at most ", std::min(H, W));
  const std::vector<int64_t> rows = tile_starts(H, tile, overlap), cols = tile_starts(W, tile, overlap);
  Tensor out, weight_sum = Tensor::zeros({H, W}, DType::f64);
  double* ws = weight_sum.data<double>();
  int64_t C = 0;
  for (int64_t r : rows) {
    const std::vector<double> wr = window(r, tile, overlap, H, rows.front(), rows.back());
    for (int64_t c : cols) {
      const std::vector<double> wc = window(c, tile, overlap, W, cols.front(), cols.back());
      const Tensor y = to_dtype(f(slice(slice(x, 2, r, r + tile), 3, c, c + tile)), DType::f64).contiguous_copy();
      HF_CHECK(y.dim() == 4 && y.size(0) == N && y.size(2) == tile && y.size(3) == tile, "tiled inference: a tile ",
               "[", N, ", ", x.size(1), ", ", tile, ", ", tile, "] gave ", y.describe(), ", expected [", N,
               ", C, ", tile, ", ", tile, "]");
      if (!out.defined()) {
        C = y.size(1);
        out = Tensor::zeros({N, C, H, W}, DType::f64);
      }
      const double* py = y.data<double>();
      double* po = out.data<double>();
      for (int64_t i = 0; i < tile; ++i)
        for (int64_t j = 0; j < tile; ++j) {
          const double w = wr[static_cast<size_t>(i)] * wc[static_cast<size_t>(j)];
          ws[(r + i) * W + c + j] += w;
          for (int64_t p = 0; p < N * C; ++p) po[(p * H + r + i) * W + c + j] += w * py[(p * tile + i) * tile + j];
        }
    }
  }
  double* po = out.data<double>();
  for (int64_t p = 0; p < N * C; ++p)
    for (int64_t k = 0; k < H * W; ++k) po[p * H * W + k] /= ws[k];
  return to_dtype(out, DType::f32);
}

}  // namespace hf::pix2pix
