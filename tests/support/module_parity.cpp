#include "tests/support/module_parity.h"

#include <gtest/gtest.h>

#include <string>

#include "framework/autograd/engine.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"

namespace hf::test {

void load_fixture_state(Module& m, const Fixture& fx, DType dtype) {
  StateDict dict;
  for (const auto& [name, t] : m.state_dict())
    dict.emplace_back(name, t.dtype() == DType::i64 ? fx.get(name) : fx.get(name, dtype));
  m.load_state_dict(dict);  // strict: every name and shape must be the reference's
}

void expect_module_parity(Module& m, const Fixture& fx, DType dtype,
                          const std::function<std::vector<Tensor>(const Tensor&)>& forward) {
  const std::string tag = std::string(" (") + dtype_name(dtype) + ")";
  const Tolerance tol = parity_tolerance(dtype);
  load_fixture_state(m, fx, dtype);
  const Tensor x = fx.get("x", dtype).set_requires_grad(true);
  const std::vector<Tensor> outs = forward(x);
  ASSERT_EQ(static_cast<int64_t>(outs.size()), fx.integer("num_outputs"));
  Tensor objective;
  for (size_t i = 0; i < outs.size(); ++i) {
    expect_close("output " + std::to_string(i) + tag, outs[i], fx.get("out:" + std::to_string(i)), tol);
    const Tensor term = sum(outs[i] * fx.get("g:" + std::to_string(i), dtype));
    objective = objective.defined() ? objective + term : term;
  }
  Tensors inputs{x};
  std::vector<std::string> names{"x"};
  for (const auto& [name, t] : m.named_parameters()) inputs.push_back(t), names.push_back(name);
  const Tensors grads = grad({objective}, inputs);
  for (size_t i = 0; i < grads.size(); ++i)
    expect_close("gradient of " + names[i] + tag, grads[i], fx.get("grad:" + names[i]), tol);
  for (const auto& [name, t] : m.named_buffers())
    if (fx.has("after:" + name)) expect_close(name + " after the forward" + tag, t, fx.get("after:" + name), tol);
}

}  // namespace hf::test
