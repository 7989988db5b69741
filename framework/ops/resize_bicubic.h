// Bicubic resizing as torch.nn.functional.interpolate(x, size, mode="bicubic", align_corners=False) computes it,
// without and with antialias: the degradation that makes super-resolution's low-resolution inputs and the bicubic
// baseline its figures compare against. Data preparation only: it records no gradient (an input that requires
// one is an error), so it never sits on a training path.
#pragma once
#include <cstdint>

#include "framework/core/tensor.h"

namespace hf {

// x [N, C, H, W] float32 or float64 -> [N, C, out_h, out_w], same dtype, contiguous.
// antialias false: Keys' cubic with A = -0.75 on the four taps around src = (dst + 0.5) in / out - 0.5, edge
// pixels repeated (torch's upsample_bicubic2d). antialias true: the cubic with A = -0.5 stretched by in / out when
// shrinking, over every tap within its support, weights normalised to sum 1 (torch's _upsample_bicubic2d_aa,
// PIL's BICUBIC).
Tensor resize_bicubic(const Tensor& x, int64_t out_h, int64_t out_w, bool antialias = false);

}  // namespace hf
