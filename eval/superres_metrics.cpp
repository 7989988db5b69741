// PSNR / SSIM of super-resolution against bicubic (paper §3.5; issue 13).
#include "eval/superres_metrics.h"

#include <algorithm>
#include <cmath>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/ops/arith.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/resize_bicubic.h"
#include "framework/ops/shape.h"
#include "models/superres/superres_pairs.h"

namespace hf::eval {

namespace {

std::vector<double> values(const Tensor& t) { return to_dtype(t, DType::f64).contiguous_copy().to_vector<double>(); }

void check_pair(const Tensor& a, const Tensor& b, const char* what) {
  HF_CHECK(a.defined() && b.defined() && a.dim() == 4 && a.shape() == b.shape(), what, ": ", a.describe(), " and ",
           b.describe(), " should be equal [N, C, H, W] shapes");
}

}  // namespace

double psnr(const Tensor& a, const Tensor& b, double range) {
  check_pair(a, b, "psnr");
  const std::vector<double> x = values(a), y = values(b);
  const int64_t n = a.size(0), per = a.numel() / n;
  double total = 0;
  for (int64_t i = 0; i < n; ++i) {
    double se = 0;
    for (int64_t k = 0; k < per; ++k) se += std::pow(x[i * per + k] - y[i * per + k], 2);
    const double mse = se / static_cast<double>(per);
    total += mse == 0 ? 100.0 : 10 * std::log10(range * range / mse);
  }
  return total / static_cast<double>(n);
}

double ssim(const Tensor& a, const Tensor& b, double range) {
  check_pair(a, b, "ssim");
  const int64_t H = a.size(2), W = a.size(3), P = a.size(0) * a.size(1), r = 5;
  HF_CHECK(H > 2 * r && W > 2 * r, "ssim: images ", a.describe(), " must be larger than the 11x11 window");
  double g[11], total_g = 0;
  for (int i = -r; i <= r; ++i) total_g += g[i + r] = std::exp(-0.5 * i * i / (1.5 * 1.5));
  for (double& v : g) v /= total_g;
  const double c1 = std::pow(0.01 * range, 2), c2 = std::pow(0.03 * range, 2);
  const std::vector<double> x = values(a), y = values(b);
  double total = 0;
  for (int64_t p = 0; p < P; ++p) {
    const double* xp = x.data() + p * H * W;
    const double* yp = y.data() + p * H * W;
    double sum = 0;
    for (int64_t i = r; i < H - r; ++i)
      for (int64_t j = r; j < W - r; ++j) {
        double mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
        for (int64_t u = -r; u <= r; ++u)
          for (int64_t v = -r; v <= r; ++v) {
            const double w = g[u + r] * g[v + r], xv = xp[(i + u) * W + j + v], yv = yp[(i + u) * W + j + v];
            mx += w * xv, my += w * yv, xx += w * xv * xv, yy += w * yv * yv, xy += w * xv * yv;
          }
        const double sx = xx - mx * mx, sy = yy - my * my, sxy = xy - mx * my;
        sum += ((2 * mx * my + c1) * (2 * sxy + c2)) / ((mx * mx + my * my + c1) * (sx + sy + c2));
      }
    total += sum / static_cast<double>((H - 2 * r) * (W - 2 * r));
  }
  return total / static_cast<double>(P);
}

SuperresFigures superres_figures(const superres::LoadedSuperres& net, const std::filesystem::path& file,
                                 uint8_t split, const superres::TileOptions& tiles) {
  HF_CHECK(!net.task.maps.empty(), "eval superres: the checkpoint records no maps (imported weights): it was not "
                                   "trained on a dataset, so there is nothing to score it on");
  NoGradGuard ng;
  const int64_t scale = net.G->scale();
  const superres::SuperresPairs pairs = superres::read_superres_pairs(file, net.task.maps, net.task.res, scale,
                                                                      net.task.blur, split, net.task.map_scale);
  SuperresFigures out;
  out.res = net.task.res;
  out.scale = scale;
  out.lo_from_dataset = pairs.lo_from_dataset;
  const superres::TileOptions whole{.tile = 0, .pad = 0};
  for (size_t k = 0; k < pairs.maps.size(); ++k) {
    const bool signed_map = pairs.maps[k] == "displacement";
    const double lo_v = signed_map ? -1.0 : 0.0, hi_v = 1.0;
    const int64_t s0 = static_cast<int64_t>(k) * pairs.subjects, s1 = s0 + pairs.subjects;
    const Tensor lo = slice(pairs.lo, 0, s0, s1).contiguous_copy(), hi = slice(pairs.hi, 0, s0, s1).contiguous_copy();
    const Tensor untiled = superres::tiled_upscale(*net.G, lo, whole);
    const Tensor tiled = superres::tiled_upscale(*net.G, lo, tiles);
    for (float d : (tiled - untiled).contiguous_copy().to_vector<float>())
      out.max_seam = std::max(out.max_seam, static_cast<double>(std::abs(d)));
    const Tensor sr = clamp(untiled, lo_v, hi_v);
    const Tensor bic = clamp(resize_bicubic(lo, hi.size(2), hi.size(3), false), lo_v, hi_v);
    SuperresScore s;
    s.map = pairs.maps[k];
    s.subjects = pairs.subjects;
    s.psnr_sr = psnr(sr, hi, hi_v - lo_v);
    s.ssim_sr = ssim(sr, hi, hi_v - lo_v);
    s.psnr_bicubic = psnr(bic, hi, hi_v - lo_v);
    s.ssim_bicubic = ssim(bic, hi, hi_v - lo_v);
    out.maps.push_back(s);
  }
  return out;
}

}  // namespace hf::eval
