// PyTorch parity of a whole module against a module_case fixture (scripts/make_torch_fixtures.py): the state dict
// loads by name (strict), then the forward outputs, the gradients of sum_i <out_i, g_i> in x and every parameter,
// and the buffers after the forward (running statistics, spectral norm's u and v), in the module's current mode.
#pragma once
#include <functional>
#include <vector>

#include "framework/nn/module.h"
#include "tests/support/fixtures.h"

namespace hf::test {

// Loads fx's tensors into every state-dict entry of m (cast to dtype; integer buffers as stored).
void load_fixture_state(Module& m, const Fixture& fx, DType dtype);

void expect_module_parity(Module& m, const Fixture& fx, DType dtype,
                          const std::function<std::vector<Tensor>(const Tensor&)>& forward);

}  // namespace hf::test
