// PyTorch parity of the pix2pix U-Net (batch norm, depth 5; instance norm, depth 5) and SPADE's multi-scale
// spectral-instance discriminator (num_D 2, n_layers 4), against fixtures from scripts/make_torch_fixtures.py (the
// reference modules written out as in pix2pix's networks.py and SPADE's discriminator.py): the state dict loads by
// name, then forward, the gradients of sum_i <out_i, g_i> in x and every parameter, and the buffers after the
// forward (batch-norm running statistics, spectral norm's u and v), all in training mode, float32 and float64.
#include <gtest/gtest.h>

#include "framework/autograd/engine.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "models/pix2pix/patch_discriminator.h"
#include "models/pix2pix/unet.h"
#include "tests/support/fixtures.h"

namespace hf::pix2pix {
namespace {

void load_fixture_state(Module& m, const test::Fixture& fx, DType dtype) {
  StateDict dict;
  for (const auto& [name, t] : m.state_dict())
    dict.emplace_back(name, t.dtype() == DType::i64 ? fx.get(name) : fx.get(name, dtype));
  m.load_state_dict(dict);  // strict: every name and shape must be the reference's
}

template <typename Forward>
void expect_module_parity(Module& m, const test::Fixture& fx, DType dtype, const Forward& forward) {
  const std::string tag = std::string(" (") + dtype_name(dtype) + ")";
  const test::Tolerance tol = test::parity_tolerance(dtype);
  load_fixture_state(m, fx, dtype);
  const Tensor x = fx.get("x", dtype).set_requires_grad(true);
  const std::vector<Tensor> outs = forward(x);
  ASSERT_EQ(static_cast<int64_t>(outs.size()), fx.integer("num_outputs"));
  Tensor objective;
  for (size_t i = 0; i < outs.size(); ++i) {
    test::expect_close("output " + std::to_string(i) + tag, outs[i], fx.get("out:" + std::to_string(i)), tol);
    const Tensor term = sum(outs[i] * fx.get("g:" + std::to_string(i), dtype));
    objective = objective.defined() ? objective + term : term;
  }
  Tensors inputs{x};
  std::vector<std::string> names{"x"};
  for (const auto& [name, t] : m.named_parameters()) inputs.push_back(t), names.push_back(name);
  const Tensors grads = grad({objective}, inputs);
  for (size_t i = 0; i < grads.size(); ++i)
    test::expect_close("gradient of " + names[i] + tag, grads[i], fx.get("grad:" + names[i]), tol);
  for (const auto& [name, t] : m.named_buffers())
    if (fx.has("after:" + name)) test::expect_close(name + " after the forward" + tag, t, fx.get("after:" + name), tol);
}

void unet_case(const char* fixture, int64_t in, int64_t out, UnetOptions opt) {
  const test::Fixture fx = test::Fixture::named(fixture);
  test::for_each_float_dtype([&](DType dtype) {
    Generator gen(1);
    UnetGenerator g(in, out, opt, gen, dtype);
    expect_module_parity(g, fx, dtype, [&](const Tensor& x) { return std::vector<Tensor>{g.forward(x, &gen)}; });
  });
}

TEST(Pix2pixParity, UnetBatchNormDepth5) {
  unet_case("unet_batch_depth5", 3, 2, {.depth = 5, .ngf = 2, .norm = "batch", .dropout = false});
}

TEST(Pix2pixParity, UnetInstanceNormDepth5) {
  unet_case("unet_instance_depth5", 4, 3, {.depth = 5, .ngf = 2, .norm = "instance", .dropout = false});
}

TEST(Pix2pixParity, MultiscaleSpectralInstanceDiscriminator) {
  const test::Fixture fx = test::Fixture::named("multiscale_discriminator");
  test::for_each_float_dtype([&](DType dtype) {
    Generator gen(1);
    MultiscaleDiscriminator d(5, {.num_D = 2, .n_layers = 4, .ndf = 2, .norm = "spectralinstance"}, gen, dtype);
    expect_module_parity(d, fx, dtype, [&](const Tensor& x) {
      std::vector<Tensor> flat;
      for (const auto& scale : d.forward(x))
        for (const Tensor& f : scale) flat.push_back(f);
      return flat;
    });
  });
}

}  // namespace
}  // namespace hf::pix2pix
