// Displacement <-> tangent-space normals in UV space by Fourier methods (spec §10.17, issue 5):
//   frankot_chellappa: integrate the gradient field of a normal map into a height field (Frankot & Chellappa,
//                      IEEE PAMI 1988): Z = (-i wx P - i wy Q) / (wx^2 + wy^2), Z(0, 0) = 0 (zero mean);
//   spectral_normals:  the inverse, normals from a height field by spectral derivatives.
// Both mirror-pad the H x W field to 2H x 2W (even reflection of the height, so the gradients' sign flips in the
// mirrored halves), which makes it periodic without the seams a plain FFT would put at the borders; the Nyquist
// frequency's derivative is zero. Round trip: frankot_chellappa(spectral_normals(h)) = h - mean(h) to rounding.
// Conventions (as `synth` writes them): heights in cm, sampled every `texel` cm; x = columns (+u), y = rows
// upwards (+v, the image top is v = 1), z out of the surface; n ~ (-dh/dx, -dh/dy, 1). Normals with n_z below
// 0.05 are treated as n_z = 0.05 (slopes above 20 are not surface detail). FFTs by Eigen's unsupported FFT module.
#pragma once
#include "framework/core/tensor.h"

namespace hf::data {

// Height field float32 [1, H, W] (cm, zero mean) from unit normals float32 [3, H, W] (components in [-1, 1]).
Tensor frankot_chellappa(const Tensor& normals, double texel);

// Unit normals float32 [3, H, W] of a height field float32 [1, H, W] (cm).
Tensor spectral_normals(const Tensor& height, double texel);

}  // namespace hf::data
