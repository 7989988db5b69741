// Activations: relu, leaky_relu, prelu, elu, tanh, sigmoid, softplus (torch semantics and defaults).
// Backwards are differentiable ops; the piecewise masks are constants (zero second derivative).
#pragma once
#include "framework/core/tensor.h"

namespace hf {

Tensor relu(const Tensor& x);
Tensor leaky_relu(const Tensor& x, double negative_slope = 0.01);
// torch.nn.PReLU: x where x > 0, else weight[c] x; x [N, C, ...], weight [C] (one learned slope a channel) or [1].
Tensor prelu(const Tensor& x, const Tensor& weight);
Tensor elu(const Tensor& x, double alpha = 1.0);
Tensor tanh(const Tensor& x);
Tensor sigmoid(const Tensor& x);
// (1/beta) * log(1 + exp(beta * x)), and x itself where beta * x > threshold.
Tensor softplus(const Tensor& x, double beta = 1.0, double threshold = 20.0);

}  // namespace hf
