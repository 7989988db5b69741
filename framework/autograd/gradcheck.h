// Finite-difference checks of autograd in float64 (like torch.autograd.gradcheck / gradgradcheck):
// the full Jacobian of every output with respect to every input that requires grad, analytic against
// central differences.
#pragma once
#include <functional>
#include <string>

#include "framework/core/tensor.h"

namespace hf {

struct GradcheckOptions {
  double eps = 1e-6;   // central-difference step
  double atol = 1e-5;  // |analytic - numeric| <= atol + rtol * |numeric|
  double rtol = 1e-3;
};

struct GradcheckResult {
  bool ok = true;
  std::string message;  // the first mismatch: output, input, element, both values
  double max_abs_error = 0.0;
};

using DiffFunction = std::function<Tensors(const Tensors&)>;

// First derivatives of f at `inputs` (float64; those with requires_grad are checked).
GradcheckResult gradcheck(const DiffFunction& f, const Tensors& inputs, const GradcheckOptions& opt = {});

// Second derivatives: checks the map (inputs, v) -> grad(f(inputs), inputs, v, create_graph=true) with
// gradcheck, v being fixed random output weights that also require grad.
GradcheckResult gradgradcheck(const DiffFunction& f, const Tensors& inputs, const GradcheckOptions& opt = {},
                              uint64_t seed = 1234);

}  // namespace hf
