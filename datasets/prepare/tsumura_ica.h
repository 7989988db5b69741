// Melanin / hemoglobin map M from a reflectance map by independent component analysis in the optical-density
// domain: Tsumura, Haneishi & Miyake, JOSA A 16(9) 1999; Tsumura et al., SIGGRAPH 2003 (shading removal); spec §1.4.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "datasets/skin/colour.h"
#include "datasets/skin/skin_model.h"
#include "framework/core/tensor.h"

namespace hf::data {

struct TsumuraIcaOptions {
  double epsilon = 1e-4;          // linear RGB is clamped to [epsilon, 1] before -ln (spec §1.4 step 1)
  int64_t max_pixels = 200000;    // the fit uses an evenly strided subset of the masked pixels beyond this
  int max_iterations = 500;       // FastICA
  double tolerance = 1e-10;       // FastICA: stop when 1 - |w_new . w_old| falls below this for both rows
  double low_percentile = 1.0;    // densities at this training percentile map to 0 ...
  double high_percentile = 99.0;  // ... and at this one to 1
  double eumelanin_share = kDefaultEumelaninShare;  // M's third channel: beta is not observable from RGB
};

// A fitted model: every masked pixel's optical density v = -ln(rgb) is
//   v = c_m * melanin_density + c_h * hemoglobin_density + bias + s * (1, 1, 1)
// with s the pixel's shading (a change of illumination intensity) and c_m, c_h >= 0 over the training pixels.
struct TsumuraIca {
  std::array<double, 3> melanin_density{};     // sigma_m, unit length, (R, G, B) absorbance
  std::array<double, 3> hemoglobin_density{};  // sigma_h, unit length
  std::array<double, 3> bias{};                // e
  std::array<double, 2> low{}, high{};         // (melanin, hemoglobin) density percentiles of the training pixels
  double epsilon = 1e-4;
  double eumelanin_share = kDefaultEumelaninShare;
  int iterations = 0;      // FastICA iterations used
  int64_t pixels = 0;      // pixels the fit used
};

// Fits on training maps C_linear (each float [3, H, W], linear RGB) restricted to `masks` (each uint8 [H, W],
// nonzero = skin; an empty vector means every texel). Deterministic for a seed (FastICA's starting rotation).
TsumuraIca fit_tsumura_ica(const std::vector<Tensor>& C_linear, const std::vector<Tensor>& masks, uint64_t seed,
                           const TsumuraIcaOptions& options = {});

// Shading-free pigment densities (c_m, c_h) of one linear RGB colour: v is projected along (1, 1, 1) onto the plane
// spanned by sigma_m and sigma_h (SIGGRAPH 2003), then solved in that plane.
std::array<double, 2> pigment_densities(const TsumuraIca& model, const Rgb& linear_rgb);
// float32 [2, H, W] raw densities (c_m, c_h) of a linear map.
Tensor pigment_density_maps(const TsumuraIca& model, const Tensor& C_linear);
// float32 [3, H, W] in [0, 1]: channel 0 melanin, 1 hemoglobin (each (c - low) / (high - low), clamped), 2 the
// documented default eumelanin share.
Tensor melanin_hemoglobin_map(const TsumuraIca& model, const Tensor& C_linear);
// The map with its melanin density multiplied by alpha and everything else (hemoglobin, shading, the residual off
// the pigment plane) kept: rgb' = rgb * exp(-(alpha - 1) c_m sigma_m). Linear in, linear out, float32 [3, H, W].
Tensor rescale_melanin(const TsumuraIca& model, const Tensor& C_linear, double alpha);

}  // namespace hf::data
