// Figures of super-resolution (paper §3.5; issue 13; docs/results.md): PSNR and SSIM of the network's upscaling of
// held-out maps against the ground truth, beside bicubic's (torch's interpolate bicubic, A = -0.75), and the largest
// difference between tiled and untiled outputs (the seams) at a given tile padding.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/core/tensor.h"
#include "models/superres/superres_model.h"
#include "models/superres/tiled_upscale.h"

namespace hf::eval {

// PSNR (dB) of a against b ([N, C, H, W], equal shapes) for values spanning `range`: 10 log10(range^2 / MSE),
// the mean over the N images (an image equal to b counts 100 dB).
double psnr(const Tensor& a, const Tensor& b, double range);
// SSIM (Wang et al. 2004): 11x11 Gaussian window sigma 1.5, valid positions only, C1 = (0.01 range)^2,
// C2 = (0.03 range)^2, averaged over channels and images (BasicSR's calculate_ssim, per channel).
double ssim(const Tensor& a, const Tensor& b, double range);

struct SuperresScore {
  std::string map;
  int64_t subjects = 0;
  double psnr_sr = 0, ssim_sr = 0, psnr_bicubic = 0, ssim_bicubic = 0;
};
struct SuperresFigures {
  std::vector<SuperresScore> maps;
  int64_t res = 0, scale = 0;
  bool lo_from_dataset = false;
  double max_seam = 0;  // max |tiled - untiled| over every map at `tiles` (network values)
};

// The loaded network on the split's (degraded or stored) inputs of `file` at its own res, each of its maps; values
// clamped to the map's range ([0, 1], displacement [-1, 1] in network values) before scoring, as saved images are.
SuperresFigures superres_figures(const superres::LoadedSuperres& net, const std::filesystem::path& file,
                                 uint8_t split, const superres::TileOptions& tiles);

}  // namespace hf::eval
