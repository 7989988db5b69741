// PyTorch parity of conv2d and conv_transpose2d (fixtures from scripts/make_torch_fixtures.py), on both conv
// backends, in float32 and float64: forward, input gradient, weight and bias gradients.
#include <gtest/gtest.h>

#include <string>

#include "framework/ops/conv.h"
#include "tests/support/fixtures.h"

namespace hf {
namespace {

using test::Fixture;
using test::ParityInputs;

// Sets the conv backend for a scope.
class BackendScope {
 public:
  explicit BackendScope(ConvBackend b) : prev_(conv_backend()) { set_conv_backend(b); }
  ~BackendScope() { set_conv_backend(prev_); }
  BackendScope(const BackendScope&) = delete;
  BackendScope& operator=(const BackendScope&) = delete;

 private:
  ConvBackend prev_;
};

void for_each_backend(const std::function<void(const std::string&)>& f) {
  for (ConvBackend b : {ConvBackend::reference, ConvBackend::onednn}) {
    BackendScope scope(b);
    f(b == ConvBackend::reference ? ", reference" : ", onednn");
  }
}

Conv2dGeometry geometry(const Fixture& fx) {
  const auto s = fx.ints("stride"), p = fx.ints("padding"), d = fx.ints("dilation");
  return Conv2dGeometry{s[0], s[1], p[0], p[1], d[0], d[1], fx.integer("groups")};
}

void conv2d_parity(const std::string& name) {
  Fixture fx = Fixture::named(name);
  const Conv2dGeometry g = geometry(fx);
  for_each_backend([&](const std::string& backend) {
    test::for_each_float_dtype([&](DType dtype) {
      test::expect_parity(fx, dtype, {"x", "w", "b"},
                          [&](const ParityInputs& in) { return conv2d(in["x"], in["w"], in["b"], g); }, {}, backend);
      test::expect_parity(fx, dtype, {"x", "w", "b"}, [&](const ParityInputs& in) {
        return conv2d(test::channels_last(in["x"]), in["w"], in["b"], g);
      }, {}, backend + ", channels-last input");
    });
  });
}

TEST(TorchParityConv, Conv2dBasic) { conv2d_parity("conv2d_basic"); }
TEST(TorchParityConv, Conv2dStride2) { conv2d_parity("conv2d_stride2"); }
TEST(TorchParityConv, Conv2dDilation) { conv2d_parity("conv2d_dilation"); }
TEST(TorchParityConv, Conv2dGroups) { conv2d_parity("conv2d_groups"); }
TEST(TorchParityConv, Conv2dDepthwise) { conv2d_parity("conv2d_depthwise"); }
TEST(TorchParityConv, Conv2dAsymmetric) { conv2d_parity("conv2d_asymmetric"); }
TEST(TorchParityConv, Conv2d1x1) { conv2d_parity("conv2d_1x1"); }
TEST(TorchParityConv, Conv2dStemStride2) { conv2d_parity("conv2d_stem_stride2"); }

void conv_transpose2d_parity(const std::string& name) {
  Fixture fx = Fixture::named(name);
  const Conv2dGeometry g = geometry(fx);
  const auto op = fx.ints("output_padding");
  for_each_backend([&](const std::string& backend) {
    test::for_each_float_dtype([&](DType dtype) {
      test::expect_parity(fx, dtype, {"x", "w", "b"}, [&](const ParityInputs& in) {
        return conv_transpose2d(in["x"], in["w"], in["b"], g, op[0], op[1]);
      }, {}, backend);
      test::expect_parity(fx, dtype, {"x", "w", "b"}, [&](const ParityInputs& in) {
        return conv_transpose2d(test::channels_last(in["x"]), in["w"], in["b"], g, op[0], op[1]);
      }, {}, backend + ", channels-last input");
    });
  });
}

TEST(TorchParityConv, ConvTranspose2dStride2) { conv_transpose2d_parity("conv_transpose2d_stride2"); }
TEST(TorchParityConv, ConvTranspose2dGroups) { conv_transpose2d_parity("conv_transpose2d_groups"); }
TEST(TorchParityConv, ConvTranspose2dK4S2) { conv_transpose2d_parity("conv_transpose2d_k4s2"); }
TEST(TorchParityConv, ConvTranspose2dAsymmetric) { conv_transpose2d_parity("conv_transpose2d_asymmetric"); }

// The scalar-argument overload agrees with the per-axis one (the k4s2 fixture has one stride, padding, dilation).
TEST(TorchParityConv, ConvTranspose2dScalarOverload) {
  Fixture fx = Fixture::named("conv_transpose2d_k4s2");
  test::for_each_float_dtype([&](DType dtype) {
    test::expect_parity(fx, dtype, {"x", "w", "b"}, [&](const ParityInputs& in) {
      return conv_transpose2d(in["x"], in["w"], in["b"], fx.ints("stride")[0], fx.ints("padding")[0],
                              fx.ints("output_padding")[0], fx.integer("groups"), fx.ints("dilation")[0]);
    });
  });
}

}  // namespace
}  // namespace hf
