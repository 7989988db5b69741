// Bicubic resizing (torch's upsample_bicubic2d and _upsample_bicubic2d_aa, ATen/native/UpSample*.cpp).
#include "framework/ops/resize_bicubic.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/threads.h"
#include "framework/ops/shape.h"

namespace hf {

namespace {

// One output sample along an axis: taps [first, first + weights.size()) of the input (indices clamped).
struct Taps {
  std::vector<int64_t> index;
  std::vector<double> weight;
};

double keys_cubic(double x, double a) {
  x = std::abs(x);
  if (x < 1) return ((a + 2) * x - (a + 3)) * x * x + 1;
  if (x < 2) return ((a * x - 5 * a) * x + 8 * a) * x - 4 * a;
  return 0;
}

std::vector<Taps> axis_taps(int64_t in, int64_t out, bool antialias) {
  const double scale = static_cast<double>(in) / static_cast<double>(out);
  std::vector<Taps> taps(static_cast<size_t>(out));
  for (int64_t i = 0; i < out; ++i) {
    Taps& t = taps[static_cast<size_t>(i)];
    if (!antialias) {
      const double src = scale * (static_cast<double>(i) + 0.5) - 0.5;
      const double f = std::floor(src), frac = src - f;
      for (int64_t k = -1; k <= 2; ++k) {
        t.index.push_back(std::clamp(static_cast<int64_t>(f) + k, int64_t{0}, in - 1));
        t.weight.push_back(keys_cubic(frac - static_cast<double>(k), -0.75));
      }
      continue;
    }
    const double support = scale >= 1 ? 2.0 * scale : 2.0, inv = scale >= 1 ? 1.0 / scale : 1.0;
    const double center = scale * (static_cast<double>(i) + 0.5);
    const int64_t lo = std::max<int64_t>(static_cast<int64_t>(center - support + 0.5), 0);
    const int64_t hi = std::min<int64_t>(static_cast<int64_t>(center + support + 0.5), in);
    double total = 0;
    for (int64_t j = lo; j < hi; ++j) {
      const double w = keys_cubic((static_cast<double>(j) - center + 0.5) * inv, -0.5);
      t.index.push_back(j);
      t.weight.push_back(w);
      total += w;
    }
    if (total != 0)
      for (double& w : t.weight) w /= total;
  }
  return taps;
}

}  // namespace

Tensor resize_bicubic(const Tensor& x, int64_t out_h, int64_t out_w, bool antialias) {
  HF_CHECK(x.defined() && x.dim() == 4 && x.size(2) > 0 && x.size(3) > 0, "resize_bicubic: input ", x.describe(),
           " should be [N, C, H, W]");
  HF_CHECK(out_h > 0 && out_w > 0, "resize_bicubic: output size ", out_h, "x", out_w, " must be positive");
  HF_CHECK(!x.requires_grad(), "resize_bicubic: records no gradient, but the input requires one");
  HF_CHECK(x.dtype() == DType::f32 || x.dtype() == DType::f64, "resize_bicubic: input ", x.describe(),
           " should be float32 or float64");
  const int64_t P = x.size(0) * x.size(1), H = x.size(2), W = x.size(3);
  const std::vector<Taps> th = axis_taps(H, out_h, antialias), tw = axis_taps(W, out_w, antialias);
  const std::vector<double> v = to_dtype(x, DType::f64).contiguous_copy().to_vector<double>();
  std::vector<double> y(static_cast<size_t>(P * out_h * out_w));
  parallel_for(P, [&](int64_t p) {
    std::vector<double> rows(static_cast<size_t>(H * out_w));  // along W first, then H (torch's aa order)
    const double* src = v.data() + p * H * W;
    for (int64_t r = 0; r < H; ++r)
      for (int64_t o = 0; o < out_w; ++o) {
        const Taps& t = tw[static_cast<size_t>(o)];
        double s = 0;
        for (size_t k = 0; k < t.index.size(); ++k) s += t.weight[k] * src[r * W + t.index[k]];
        rows[static_cast<size_t>(r * out_w + o)] = s;
      }
    double* dst = y.data() + p * out_h * out_w;
    for (int64_t o = 0; o < out_h; ++o) {
      const Taps& t = th[static_cast<size_t>(o)];
      for (int64_t c = 0; c < out_w; ++c) {
        double s = 0;
        for (size_t k = 0; k < t.index.size(); ++k)
          s += t.weight[k] * rows[static_cast<size_t>(t.index[k] * out_w + c)];
        dst[o * out_w + c] = s;
      }
    }
  });
  return to_dtype(Tensor::from_vector<double>(y, {x.size(0), x.size(1), out_h, out_w}), x.dtype());
}

}  // namespace hf
