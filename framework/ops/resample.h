// Resampling of NCHW tensors of any strides (channels-last included; outputs keep the input's memory order):
// StyleGAN2-ADA's upfirdn2d FIR resampler with its filter helpers, torch.nn.functional.interpolate's nearest
// and bilinear (align_corners=False) resizes, and pixel (un)shuffle. Each resampler is a linear map whose
// backward is its adjoint and whose adjoint's backward is the map again, so derivatives of any order are free.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "framework/core/tensor.h"

namespace hf {

// Per-axis parameters of upfirdn2d (StyleGAN2-ADA's up=[upx, upy], down=[downx, downy], padding=[x0, x1, y0, y1]).
struct Upfirdn2dParams {
  int64_t upx = 1, upy = 1;
  int64_t downx = 1, downy = 1;
  int64_t padx0 = 0, padx1 = 0, pady0 = 0, pady1 = 0;  // negative values crop
  bool flip_filter = false;
  double gain = 1.0;
};

// StyleGAN2-ADA's upfirdn2d (_upfirdn2d_ref): upsample by inserting up-1 zeros after every sample, pad (negative
// padding crops), convolve with the filter times gain (flipped unless flip_filter, i.e. a true convolution by
// default), keep every down-th sample. filter: a constant (it gets no gradient) of any floating dtype, 2-D
// [fh, fw] or 1-D [k] (separable: the filter along both axes, so the 2-D filter is its outer product).
// The gradient is again an upfirdn2d (up and down swapped, flip toggled, padding transformed, same gain).
Tensor upfirdn2d(const Tensor& x, const Tensor& filter, const Upfirdn2dParams& params);
Tensor upfirdn2d(const Tensor& x, const Tensor& filter, int64_t up = 1, int64_t down = 1,
                 std::array<int64_t, 4> padding = {0, 0, 0, 0}, bool flip_filter = false, double gain = 1.0);

// StyleGAN2-ADA's setup_filter: a 1-D tap list becomes its 2-D outer product unless separable (default: separable
// when it has 8 or more taps), normalised to sum 1, optionally flipped, times gain^(ndim/2). {1, 3, 3, 1} gives
// the 4x4 filter outer([1,3,3,1], [1,3,3,1]) / 64.
Tensor setup_filter(const std::vector<double>& taps, bool normalize = true, bool flip_filter = false,
                    double gain = 1.0, std::optional<bool> separable = std::nullopt, DType dtype = DType::f32);

// StyleGAN2-ADA's upsample2d / downsample2d: upfirdn2d with the padding that centres the filter (plus `padding`,
// x0, x1, y0, y1), upsample2d with gain * up^2 so that the mean is kept.
Tensor upsample2d(const Tensor& x, const Tensor& filter, int64_t up = 2, std::array<int64_t, 4> padding = {0, 0, 0, 0},
                  bool flip_filter = false, double gain = 1.0);
Tensor downsample2d(const Tensor& x, const Tensor& filter, int64_t down = 2,
                    std::array<int64_t, 4> padding = {0, 0, 0, 0}, bool flip_filter = false, double gain = 1.0);

// torch.nn.functional.interpolate(x, size=(out_h, out_w), mode="nearest"): src = min(floor(dst * in / out), in - 1),
// with torch's single-precision scale.
Tensor resize_nearest(const Tensor& x, int64_t out_h, int64_t out_w);
// The adjoint: each g element added to the source pixel resize_nearest read it from (input_shape [N, C, H, W]).
Tensor resize_nearest_backward(const Tensor& g, const Shape& input_shape);

// torch.nn.functional.interpolate(x, size=(out_h, out_w), mode="bilinear", align_corners=False):
// src = max((dst + 0.5) * in / out - 0.5, 0), blending floor(src) and the next pixel (the last pixel repeats
// at the far edge), no antialiasing when shrinking.
Tensor resize_bilinear(const Tensor& x, int64_t out_h, int64_t out_w);
// The adjoint: each g element spread onto its four source pixels with the bilinear weights.
Tensor resize_bilinear_backward(const Tensor& g, const Shape& input_shape);

// torch.nn.functional.pixel_shuffle: [*, C*r*r, H, W] -> [*, C, H*r, W*r], and its inverse pixel_unshuffle.
Tensor pixel_shuffle(const Tensor& x, int64_t r);
Tensor pixel_unshuffle(const Tensor& x, int64_t r);

}  // namespace hf
