// StyleGAN2's path-length regulariser (Karras et al. 2020 §3.2; stylegan2-ada-pytorch training/loss.py, phase
// Greg; spec §3.5-3.6): with y ~ N(0, I)/sqrt(HW), L = sqrt(mean over ws of sum (d(G(w).y)/dw)^2) per sample, a
// running mean a <- lerp(a, mean L, decay) and the penalty (L - a)^2, differentiable in G's weights (double
// backward).
#pragma once
#include <functional>

#include "framework/core/rng.h"
#include "framework/core/tensor.h"

namespace hf::losses {

struct PathLength {
  Tensor penalty;   // [N] (L - a)^2, differentiable
  Tensor lengths;   // [N] L
  double mean = 0;  // the updated running mean a (the caller stores it)
};

// ws [N, num_ws, w_dim] (with a graph to the mapping, or a leaf that requires grad); synthesis(ws) -> [N, C, H, W].
PathLength path_length_penalty(const std::function<Tensor(const Tensor&)>& synthesis, const Tensor& ws,
                               double running_mean, double decay, Generator& gen);

}  // namespace hf::losses
