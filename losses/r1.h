// The R1 gradient penalty (Mescheder et al. 2018; StyleGAN2 as in stylegan2-ada-pytorch training/loss.py, phase
// Dreg; spec §3.5-3.6) by exact double backward: ||grad_x D(x)||^2 with create_graph, so its gradient with
// respect to D's weights is a second derivative the engine takes (docs/engine.md).
#pragma once
#include <functional>

#include "framework/core/tensor.h"

namespace hf::losses {

// Per sample ||d sum(D(x)) / dx_n||^2, [N], on a detached copy of `reals` [N, ...]; differentiable in D's weights.
Tensor r1_penalty(const std::function<Tensor(const Tensor&)>& discriminator, const Tensor& reals);

}  // namespace hf::losses
