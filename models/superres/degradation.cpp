// The degradation of super-resolution's training pairs (paper §3.5; spec §7.2).
#include "models/superres/degradation.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/threads.h"
#include "framework/ops/resize_bicubic.h"
#include "framework/ops/shape.h"

namespace hf::superres {

Tensor gaussian_blur(const Tensor& x, double sigma) {
  HF_CHECK(x.defined() && x.dim() == 4, "gaussian_blur: input ", x.describe(), " should be [N, C, H, W]");
  HF_CHECK(sigma > 0 && std::isfinite(sigma), "gaussian_blur: sigma ", sigma, " must be positive");
  const auto r = static_cast<int64_t>(std::ceil(3 * sigma));
  std::vector<double> k(static_cast<size_t>(2 * r + 1));
  double total = 0;
  for (int64_t i = -r; i <= r; ++i) total += k[static_cast<size_t>(i + r)] = std::exp(-0.5 * i * i / (sigma * sigma));
  for (double& v : k) v /= total;
  const int64_t P = x.size(0) * x.size(1), H = x.size(2), W = x.size(3);
  std::vector<double> v = to_dtype(x, DType::f64).contiguous_copy().to_vector<double>();
  parallel_for(P, [&](int64_t p) {
    double* img = v.data() + p * H * W;
    std::vector<double> tmp(static_cast<size_t>(H * W));
    for (int64_t y = 0; y < H; ++y)
      for (int64_t c = 0; c < W; ++c) {
        double s = 0;
        for (int64_t i = -r; i <= r; ++i)
          s += k[static_cast<size_t>(i + r)] * img[y * W + std::clamp(c + i, int64_t{0}, W - 1)];
        tmp[static_cast<size_t>(y * W + c)] = s;
      }
    for (int64_t y = 0; y < H; ++y)
      for (int64_t c = 0; c < W; ++c) {
        double s = 0;
        for (int64_t i = -r; i <= r; ++i)
          s += k[static_cast<size_t>(i + r)] * tmp[static_cast<size_t>(std::clamp(y + i, int64_t{0}, H - 1) * W + c)];
        img[y * W + c] = s;
      }
  });
  return to_dtype(Tensor::from_vector<double>(v, x.shape()), x.dtype());
}

Tensor degrade(const Tensor& hi, int64_t scale, double blur_sigma) {
  HF_CHECK(hi.defined() && hi.dim() == 4 && scale >= 1 && hi.size(2) % scale == 0 && hi.size(3) % scale == 0,
           "superres: the map ", hi.describe(), " should be [N, C, H, W] with H and W multiples of the scale ", scale);
  const Tensor h = blur_sigma > 0 ? gaussian_blur(hi, blur_sigma) : hi;
  return resize_bicubic(h, hi.size(2) / scale, hi.size(3) / scale, true);
}

}  // namespace hf::superres
