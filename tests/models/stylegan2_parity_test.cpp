// PyTorch parity of the texture generator's blocks (fixtures from scripts/make_stylegan2_fixtures.py, written from
// stylegan2-ada-pytorch's SynthesisLayer, ToRGBLayer and resnet DiscriminatorBlock), in float32 and float64: forward
// and every input and weight gradient.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/ops/ops.h"
#include "models/stylegan2/discriminator.h"
#include "models/stylegan2/modulated_conv.h"
#include "tests/support/fixtures.h"

namespace hf::stylegan2 {
namespace {

TEST(StyleGan2Parity, SynthesisLayerUpsampling) {
  const test::Fixture fx = test::Fixture::named("stylegan2/sg2_synthesis_layer_up");
  test::for_each_float_dtype([&](DType dtype) {
    test::expect_parity(fx, dtype, {"x", "w", "s", "b", "strength"}, [&](const test::ParityInputs& in) {
      const Tensor f = setup_filter({1, 3, 3, 1}, true, false, 1.0, {}, dtype);
      const Tensor noise = reshape(in["noise"], {1, 1, 8, 8}) * in["strength"];
      return bias_act(modulated_conv2d(in["x"], in["w"], in["s"], noise, true, f, 2, 1), in["b"], Activation::lrelu);
    }, {"noise"});
  });
}

TEST(StyleGan2Parity, ToRGB) {
  const test::Fixture fx = test::Fixture::named("stylegan2/sg2_torgb");
  test::for_each_float_dtype([&](DType dtype) {
    test::expect_parity(fx, dtype, {"x", "w", "s", "b"}, [&](const test::ParityInputs& in) {
      const Tensor s = in["s"] * (1.0 / std::sqrt(5.0));
      return bias_act(modulated_conv2d(in["x"], in["w"], s, Tensor(), false), in["b"], Activation::linear);
    });
  });
}

TEST(StyleGan2Parity, DiscriminatorBlock) {
  const test::Fixture fx = test::Fixture::named("stylegan2/sg2_discriminator_block");
  test::for_each_float_dtype([&](DType dtype) {
    Generator gen(0, 0);
    DiscriminatorBlock block(3, 3, 4, 8, 1, gen, dtype);
    test::expect_parity(fx, dtype, {"x", "w0", "b0", "w1", "b1", "wskip"}, [&](const test::ParityInputs& in) {
      // The fixture's weights in place of the block's own (the members the forward reads).
      block.conv0->weight = in["w0"];
      block.conv0->bias = in["b0"];
      block.conv1->weight = in["w1"];
      block.conv1->bias = in["b1"];
      block.skip->weight = in["wskip"];
      return block.forward(in["x"]);
    });
  });
}

}  // namespace
}  // namespace hf::stylegan2
