// StyleGAN's minibatch standard deviation layer (paper §3.2, its discriminators; spec §3.4; stylegan2-ada-pytorch
// training/networks.py MinibatchStdLayer): the std over groups of G samples, averaged over channels and pixels,
// appended as num_channels extra feature maps.
#pragma once
#include <cstdint>

#include "framework/core/tensor.h"

namespace hf::stylegan2 {

// x [N, C, H, W] -> [N, C + F, H, W], G = min(group_size, N) (N must be a multiple of G), sample n in group
// n mod (N / G) as stylegan2-ada's reshape(G, -1, ...) puts it; C must be a multiple of F.
Tensor minibatch_std(const Tensor& x, int64_t group_size = 4, int64_t num_channels = 1);

}  // namespace hf::stylegan2
