// The backward engine: runs nodes in reverse topological order (ties broken by creation order, so the
// summation order of gradients, and hence the result, is the same every run).
#pragma once
#include <optional>

#include "framework/core/tensor.h"

namespace hf {

// Accumulates d(roots)/d(leaf) into every reachable leaf's .grad. grad_roots[i] may be undefined for a
// one-element root (then 1). keep_graph keeps saved tensors for another backward.
void run_backward(const Tensors& roots, const Tensors& grad_roots, bool keep_graph, bool create_graph);

// Gradients of `outputs` (weighted by grad_outputs; undefined entries mean 1 for one-element outputs) with
// respect to `inputs`, returned rather than accumulated. With create_graph the results are differentiable.
// retain_graph defaults to create_graph. An input the outputs do not depend on is an error unless
// allow_unused, when its gradient is undefined.
Tensors grad(const Tensors& outputs, const Tensors& inputs, const Tensors& grad_outputs = {},
             bool create_graph = false, std::optional<bool> retain_graph = std::nullopt, bool allow_unused = false);

}  // namespace hf
