// conv2d_resample (paper §3.2; stylegan2-ada-pytorch torch_utils/ops/conv2d_resample.py): a 2-D convolution fused
// with FIR up- or down-sampling by 2, as the synthesis layers (up) and discriminator layers (down) use it.
#pragma once
#include <cstdint>

#include "framework/core/tensor.h"

namespace hf::stylegan2 {

// x [N, I, H, W], w [O, I, k, k], f the FIR filter (setup_filter), padding the conv's (k / 2):
//   up 2:   conv_transpose2d(x, w^T, stride 2) then the FIR with gain 4  -> [N, O, 2H, 2W]
//   down 2: the FIR (k > 1: then a stride-2 conv; k = 1: FIR with down 2, then the 1x1 conv) -> [N, O, H/2, W/2]
//   else:   conv2d(x, w, padding)
// The weight is used unflipped, as stylegan2-ada does for the layers here (flip_weight = up == 1 for convs, and
// not flip_weight for the transposed one), so its state dicts convert unchanged.
Tensor conv2d_resample(const Tensor& x, const Tensor& w, const Tensor& f, int64_t up = 1, int64_t down = 1,
                       int64_t padding = 0);

}  // namespace hf::stylegan2
