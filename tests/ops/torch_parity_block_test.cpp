// PyTorch parity of a small block, conv2d 3x3 -> instance_norm -> leaky_relu(0.2) -> avg_pool2d 2x2 (fixture from
// scripts/make_torch_fixtures.py), on both conv backends, in float32 and float64: forward, input gradient, conv
// weight and bias gradients.
#include <gtest/gtest.h>

#include "framework/autograd/engine.h"
#include "framework/ops/activation.h"
#include "framework/ops/conv.h"
#include "framework/ops/norm.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/pool.h"
#include "framework/ops/reduce.h"
#include "tests/support/fixtures.h"

namespace hf {
namespace {

Tensor block(const Tensor& x, const Tensor& w, const Tensor& b, double slope, double eps) {
  Tensor h = conv2d(x, w, b, conv_geometry(1, 1));
  h = instance_norm(h, Tensor(), Tensor(), Tensor(), Tensor(), true, 0.1, eps);
  return avg_pool2d(leaky_relu(h, slope), 2);
}

const char* backend_label(ConvBackend b) { return b == ConvBackend::reference ? "reference" : "onednn"; }

TEST(TorchParityBlock, ConvInstanceNormLeakyReluAvgPool) {
  test::Fixture fx = test::Fixture::named("block_conv_in_lrelu_pool");
  const double slope = fx.number("negative_slope"), eps = fx.number("eps");
  const ConvBackend prev = conv_backend();
  for (ConvBackend be : {ConvBackend::reference, ConvBackend::onednn}) {
    set_conv_backend(be);
    test::for_each_float_dtype([&](DType dtype) {
      test::expect_parity(fx, dtype, {"x", "w", "b"}, [&](const test::ParityInputs& in) {
        return block(in["x"], in["w"], in["b"], slope, eps);
      }, {}, std::string(", ") + backend_label(be));
    });
  }
  set_conv_backend(prev);
}

// Second derivatives against torch's: r1 = sum(gx^2), gx = d<block(x), gy>/dx built with create_graph, and the
// gradients of r1 with respect to x, w and b (b's is zero up to rounding: instance norm removes it).
TEST(TorchParityBlock, SecondOrderR1Penalty) {
  test::Fixture fx = test::Fixture::named("block_conv_in_lrelu_pool");
  const double slope = fx.number("negative_slope"), eps = fx.number("eps");
  const ConvBackend prev = conv_backend();
  for (ConvBackend be : {ConvBackend::reference, ConvBackend::onednn}) {
    set_conv_backend(be);
    test::for_each_float_dtype([&](DType dtype) {
      const std::string tag = std::string("block r1 (") + dtype_name(dtype) + ", " + backend_label(be) + ")";
      // float32 second derivatives pass through two backward passes: a looser absolute tolerance.
      const test::Tolerance tol = dtype == DType::f32 ? test::Tolerance{1e-4, 1e-3} : test::parity_tolerance(dtype);
      Tensors in;
      for (const char* n : {"x", "w", "b"}) in.push_back(fx.get(n, dtype).set_requires_grad(true));
      Tensor y = block(in[0], in[1], in[2], slope, eps);
      Tensor gx = grad({y}, {in[0]}, {fx.get("gy", dtype)}, /*create_graph=*/true)[0];
      Tensor r1 = sum(square(gx));
      test::expect_close(tag + " value", r1, fx.get("r1"), tol);
      Tensors g2 = grad({r1}, in);
      test::expect_close(tag + " gradient of x", g2[0], fx.get("r1_gx"), tol);
      test::expect_close(tag + " gradient of w", g2[1], fx.get("r1_gw"), tol);
      test::expect_close(tag + " gradient of b", g2[2], fx.get("r1_gb"), tol);
    });
  }
  set_conv_backend(prev);
}

}  // namespace
}  // namespace hf
