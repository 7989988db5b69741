// The high-frequency map H (spec §1.3, issue 5; Sobel & Feldman 1973): the Sobel gradient magnitude of C's
// luminance, divided by one global constant (the training split's 99.5th percentile) and clipped to [0, 1].
// Luminance Y = 0.299 R + 0.587 G + 0.114 B (Rec. 601 weights) on the sRGB-encoded values, as the networks see C.
// Kernels Gx = [[-1,0,1],[-2,0,2],[-1,0,1]], Gy = Gx^T, replicate padding at the borders.
#pragma once
#include <vector>

#include "framework/core/tensor.h"

namespace hf::data {

// Y of a float [3, H, W] image: float32 [H, W].
Tensor luminance(const Tensor& rgb);

// sqrt(Gx^2 + Gy^2) of a float [H, W] image: float32 [H, W].
Tensor sobel_magnitude(const Tensor& image);

// The q-th percentile (q in [0, 100]) of `values` by linear interpolation between order statistics (NumPy's
// default); `values` is reordered.
double percentile(std::vector<float>& values, double q);

// min(magnitude / scale, 1); scale <= 0 (a flat training set) gives zeros.
Tensor normalise_high_frequency(const Tensor& magnitude, double scale);

}  // namespace hf::data
