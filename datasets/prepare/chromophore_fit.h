// Per-texel inverse of the biophysical skin model (../shared/docs/skin-model.md, "Estimating M from a real
// albedo"): least-squares (C_m, C_h) for an observed linear RGB, a check on Tsumura's ICA. Levenberg-Marquardt on
// the SkinLut (Ceres is not available), residual in optical density, with an optional darkening along (1,1,1).
#pragma once
#include "datasets/skin/skin_model.h"
#include "framework/core/tensor.h"

namespace hf::data {

struct ChromophoreFitOptions {
  double eumelanin_share = kDefaultEumelaninShare;  // held fixed: RGB cannot separate beta from C_m
  double oxygenation = 0.75;                        // held fixed
  double epsilon = 1e-4;                            // linear RGB clamped to [epsilon, 1] before -ln
  int grid = 12;                                    // coarse start: grid x grid candidates on the LUT's sqrt scale
  int max_iterations = 30;
  // Also fit a darkening exp(-s), s >= 0. Off by default: a light-stage albedo has no shading, and with it on a
  // dark skin and a lighter one in shadow are nearly indistinguishable (only light skin separates them).
  bool fit_shading = false;
};

struct ChromophoreFit {
  double melanin = 0.0;   // C_m
  double blood = 0.0;     // C_h
  double shading = 0.0;   // s >= 0: the fitted darkening exp(-s) (0 when fit_shading is off)
  double residual = 0.0;  // |d_obs - d_model - s (1,1,1)|, optical density units
  int iterations = 0;
};

// The (C_m, C_h) in the LUT's domain whose colour, darkened by exp(-s), best matches `linear_rgb`.
ChromophoreFit fit_chromophores(const SkinLut& lut, const Rgb& linear_rgb, const ChromophoreFitOptions& options = {});
// float32 [3, H, W] M map (C_m / kMelaninMax, C_h / kBloodMax, beta) of a linear map [3, H, W]; parallel over rows.
Tensor fit_chromophore_map(const SkinLut& lut, const Tensor& C_linear, const ChromophoreFitOptions& options = {});

}  // namespace hf::data
