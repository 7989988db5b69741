// Batch and instance normalisation with torch's semantics, composed from differentiable primitives (mean, sub,
// mul, rsqrt), so gradients of any order come for free. Optional tensors are passed undefined (Tensor()).
#pragma once
#include "framework/core/tensor.h"

namespace hf {

// x: [N, C, ...]. training: normalise with the batch statistics over every axis but 1 (biased variance) and, when
// running_mean / running_var are given, update them in place (no-grad) as (1 - momentum) * running + momentum *
// batch statistic, the variance being the unbiased one. Eval: normalise with the running statistics (then required).
// weight / bias: [C] affine parameters, each optional. All defined tensors share x's dtype; stats are [C].
Tensor batch_norm(const Tensor& x, const Tensor& running_mean, const Tensor& running_var, const Tensor& weight,
                  const Tensor& bias, bool training, double momentum = 0.1, double eps = 1e-5);

// x: [N, C, spatial...]. use_input_stats: normalise each (sample, channel) over its spatial axes and, when running
// stats are given, update them with the batch mean of the per-instance mean and unbiased variance (as
// torch.nn.functional.instance_norm). Otherwise normalise with the running statistics (then required).
Tensor instance_norm(const Tensor& x, const Tensor& running_mean, const Tensor& running_var, const Tensor& weight,
                     const Tensor& bias, bool use_input_stats, double momentum = 0.1, double eps = 1e-5);

}  // namespace hf
