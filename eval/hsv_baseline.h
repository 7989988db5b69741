// The HSV baseline of Table 3 (paper §4.3; spec §9.3): what an artist's global colour adjustment does. Additive
// offsets (ΔH, ΔS, ΔV) applied to every texel of C_src's HSV — hue wraps, S and V clamped to [0, 1] — fitted with
// Ceres so that the mean skin colour of the result (CIELAB, over the skin mask) matches C_tgt's.
#pragma once
#include "datasets/skin/colour.h"
#include "framework/core/tensor.h"

namespace hf::eval {

struct HsvOffset {
  double hue = 0, saturation = 0, value = 0;  // added to h, s, v in [0, 1] units
};

// C sRGB-encoded [3, H, W] -> the offset map, sRGB-encoded [3, H, W].
Tensor apply_hsv_offset(const Tensor& C_srgb, const HsvOffset& offset);

struct HsvFit {
  HsvOffset offset;
  double residual_lab = 0;  // |mean skin Lab(C_hsv) - target| after the fit (ΔE*ab)
  double start_residual_lab = 0;  // the same with no offset: how far C_src's skin is from the target
  int iterations = 0;
};

// The offset taking C_src's mean Lab over `skin` (uint8 [H, W], nonzero inside) to `target` (Ceres, trust region
// from hue offsets 0 and +-0.1, central differences; the best of those and of no offset). hf::Error when the mask selects no texel.
HsvFit fit_hsv_offset(const Tensor& C_src_srgb, const Tensor& skin, const data::Lab& target);

}  // namespace hf::eval
