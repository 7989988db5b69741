// pix2pix's U-Net and SPADE's multi-scale PatchGAN (models/pix2pix): shapes at several depths, the state-dict names
// of the reference code, dropout only in training, eval determinism, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "framework/core/error.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "models/pix2pix/patch_discriminator.h"
#include "models/pix2pix/unet.h"
#include "tests/support/op_check.h"

namespace hf::pix2pix {
namespace {

bool has_name(const Module& m, const std::string& name) {
  for (const auto& [n, t] : m.state_dict())
    if (n == name) return true;
  return false;
}

TEST(UnetGenerator, ShapesAtSeveralDepths) {
  for (int64_t depth : {2, 4, 5, 6}) {
    for (const char* norm : {"batch", "instance"}) {
      Generator gen(1);
      UnetOptions o{.depth = depth, .ngf = 4, .norm = norm};
      UnetGenerator g(4, 3, o, gen);
      const int64_t r = std::max<int64_t>(int64_t{1} << depth, 16);
      // instance norm needs more than one pixel a plane: its innermost up-norm works on 2x2
      const Tensor y = g.forward(Tensor::zeros({2, 4, r, r}), &gen);
      EXPECT_EQ(y.shape(), (Shape{2, 3, r, r})) << "depth " << depth << " " << norm;
      EXPECT_EQ(g.size_multiple(), int64_t{1} << depth);
    }
  }
}

TEST(UnetGenerator, Pix2pixStateDictNamesAndChannels) {
  Generator gen(2);
  UnetGenerator g(4, 3, {.depth = 6, .ngf = 2, .norm = "batch"}, gen);
  // Outermost: 0 downconv (no bias with batch norm), 1 submodule, 3 upconv (bias) -> tanh.
  EXPECT_TRUE(has_name(g, "model.model.0.weight"));
  EXPECT_FALSE(has_name(g, "model.model.0.bias"));
  EXPECT_TRUE(has_name(g, "model.model.3.bias"));
  // Level 1: 1 downconv, 2 downnorm, 3 submodule, 5 upconv, 6 upnorm.
  EXPECT_TRUE(has_name(g, "model.model.1.model.2.running_var"));
  EXPECT_TRUE(has_name(g, "model.model.1.model.6.num_batches_tracked"));
  // Innermost (level 5): 1 downconv, 3 upconv, 4 upnorm.
  const std::string inner = "model.model.1.model.3.model.3.model.3.model.3.model.";
  EXPECT_TRUE(has_name(g, inner + "1.weight"));
  EXPECT_TRUE(has_name(g, inner + "4.weight"));
  std::map<std::string, Shape> shapes;
  for (const auto& [n, t] : g.named_parameters()) shapes[n] = t.shape();
  EXPECT_EQ(shapes["model.model.0.weight"], (Shape{2, 4, 4, 4}));
  EXPECT_EQ(shapes["model.model.3.weight"], (Shape{4, 3, 4, 4}));  // 2 ngf in (the skip concat)
  EXPECT_EQ(shapes[inner + "1.weight"], (Shape{16, 16, 4, 4}));    // ngf x 8 from level 3 on
  EXPECT_EQ(shapes[inner + "3.weight"], (Shape{16, 16, 4, 4}));    // innermost: no concat
  UnetGenerator in(3, 1, {.depth = 5, .ngf = 2, .norm = "instance"}, gen);
  EXPECT_TRUE(has_name(in, "model.model.0.bias"));  // convs have a bias with instance norm
}

TEST(UnetGenerator, DropoutOnlyInTrainingAndEvalIsDeterministic) {
  Generator gen(3);
  UnetGenerator g(3, 3, {.depth = 6, .ngf = 2, .norm = "instance", .dropout = true}, gen);
  Generator data(4);
  const Tensor x = Tensor::randn({1, 3, 64, 64}, data);
  Generator n1(5), n2(6);
  const auto a = g.forward(x, &n1).to_double_vector();
  const auto b = g.forward(x, &n2).to_double_vector();
  EXPECT_NE(a, b);  // the level-4 block's dropout
  g.eval();
  const auto c = g.forward(x, nullptr).to_double_vector();
  const auto d = g.forward(x, nullptr).to_double_vector();
  EXPECT_EQ(c, d);
  for (double v : c) ASSERT_TRUE(v > -1 && v < 1);
  test::expect_error([&] { g.forward(Tensor::zeros({1, 3, 48, 48}), nullptr); }, "multiples of 2^depth = 64");
  test::expect_error([&] { g.forward(Tensor::zeros({1, 4, 64, 64}), nullptr); }, "UnetGenerator");
}

TEST(MultiscaleDiscriminator, ShapesNamesAndFeatures) {
  Generator gen(7);
  MultiscaleDiscriminator d(7, {.num_D = 2, .n_layers = 4, .ndf = 4}, gen);
  EXPECT_TRUE(has_name(d, "discriminator_0.model0.0.weight"));
  EXPECT_TRUE(has_name(d, "discriminator_0.model0.0.bias"));
  EXPECT_TRUE(has_name(d, "discriminator_1.model1.0.0.weight_orig"));
  EXPECT_TRUE(has_name(d, "discriminator_1.model3.0.0.weight_u"));
  EXPECT_FALSE(has_name(d, "discriminator_0.model1.0.0.bias"));  // removed before the instance norm
  EXPECT_TRUE(has_name(d, "discriminator_0.model4.0.bias"));
  const DiscriminatorOutputs out = d.forward(Tensor::zeros({2, 7, 64, 64}));
  ASSERT_EQ(out.size(), 2u);
  // spec §4.3 at 256: 129 -> 65 -> 33 -> 34 -> 35; here at 64 and at its half, 32.
  const std::vector<int64_t> s0{33, 17, 9, 10, 11}, s1{17, 9, 5, 6, 7};
  const std::vector<int64_t> ch{4, 8, 16, 32, 1};
  for (size_t s = 0; s < 2; ++s) {
    ASSERT_EQ(out[s].size(), 5u);
    for (size_t l = 0; l < 5; ++l) {
      const int64_t r = s == 0 ? s0[l] : s1[l];
      EXPECT_EQ(out[s][l].shape(), (Shape{2, ch[l], r, r})) << "scale " << s << " layer " << l;
    }
  }
  for (int64_t layers : {1, 3}) {
    MultiscaleDiscriminator d3(4, {.num_D = 3, .n_layers = layers, .ndf = 2, .norm = "instance"}, gen);
    const DiscriminatorOutputs o = d3.forward(Tensor::zeros({1, 4, 32, 32}));
    ASSERT_EQ(o.size(), 3u);
    EXPECT_EQ(o[2].size(), static_cast<size_t>(layers + 1));
    EXPECT_EQ(o[2].back().size(1), 1);
  }
  test::expect_error([&] { d.forward(Tensor::zeros({1, 6, 32, 32})); }, "MultiscaleDiscriminator");
}

}  // namespace
}  // namespace hf::pix2pix
