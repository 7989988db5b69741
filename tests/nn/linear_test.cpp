#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/error.h"
#include "framework/nn/init.h"
#include "framework/nn/linear.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;
using test::expect_near;

TEST(Linear, ForwardMatchesHandComputation) {
  Generator gen(1);
  Linear lin(3, 2, gen);
  lin.load_state_dict({{"weight", Tensor::from_values({1, 2, 3, -1, 0, 0.5}, {2, 3})},
                       {"bias", Tensor::from_values({0.5, -1}, {2})}});
  Tensor x = Tensor::from_values({1, 0, -1, 2, 1, 0}, {2, 3});
  // [1,0,-1].[1,2,3] + 0.5 = -1.5, [1,0,-1].[-1,0,0.5] - 1 = -2.5; [2,1,0] rows: 4.5, -3.
  expect_near(lin(x).to_double_vector(), {-1.5, -2.5, 4.5, -3}, 1e-6);
  // Leading dims pass through.
  Tensor y = lin(Tensor::from_values({1, 0, -1, 2, 1, 0}, {2, 1, 3}));
  EXPECT_EQ(y.shape(), (Shape{2, 1, 2}));
  Linear nobias(3, 2, false, gen);
  EXPECT_EQ(nobias.named_parameters().size(), 1u);
  EXPECT_FALSE(nobias.bias.defined());
}

TEST(Linear, TorchDefaultInitBoundsAndDeterminism) {
  Generator g1(7), g2(7);
  Linear a(16, 32, g1), b(16, 32, g2);
  const double bound = 1.0 / std::sqrt(16.0);
  double wmax = 0, bmax = 0;
  for (double v : a.weight.to_double_vector()) wmax = std::max(wmax, std::abs(v));
  for (double v : a.bias.to_double_vector()) bmax = std::max(bmax, std::abs(v));
  EXPECT_LE(wmax, bound);
  EXPECT_GT(wmax, 0.9 * bound);  // 512 draws reach the edge of U(-b, b)
  EXPECT_LE(bmax, bound);
  EXPECT_GT(bmax, 0.5 * bound);
  EXPECT_EQ(a.weight.to_vector<float>(), b.weight.to_vector<float>());
  EXPECT_EQ(a.bias.to_vector<float>(), b.bias.to_vector<float>());
  EXPECT_TRUE(a.weight.requires_grad());
}

TEST(Linear, GradientsWithParametersAsInputs) {
  Generator gen(3);
  Linear lin(3, 2, gen, DType::f64);
  Tensor x = test::uniform64({4, 3}, 1);
  Tensor w = test::uniform64({2, 3}, 2);
  Tensor b = test::uniform64({2}, 3);
  // The forward with its parameters swapped for the checked inputs.
  test::expect_gradients("Linear", [&](const Tensors& in) {
    lin.weight = in[1];
    lin.bias = in[2];
    return Tensors{lin(in[0])};
  }, {x, w, b});
}

TEST(Linear, WrongInputIsAnError) {
  Generator gen(1);
  Linear lin(3, 2, gen);
  expect_error([&] { lin(Tensor::zeros({2, 4})); }, {"Linear(3 -> 2)", "float32[2,4]", "last dimension 3"});
  expect_error([&] { lin(Tensor::scalar(1.0)); }, {"Linear(3 -> 2)", "float32[]"});
  expect_error([&] { Linear(0, 2, gen); }, {"Linear", "positive"});
}

TEST(EqualizedLinear, ForwardAppliesRuntimeGains) {
  Generator gen(1);
  EqualizedLinear fc(3, 2, gen, {.lr_multiplier = 0.5, .bias_init = 1.0});
  EXPECT_EQ(fc.bias.to_vector<float>(), (std::vector<float>{1, 1}));
  EXPECT_DOUBLE_EQ(fc.weight_gain, 0.5 / std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(fc.bias_gain, 0.5);
  fc.load_state_dict({{"weight", Tensor::from_values({1, 2, 3, -1, 0, 0.5}, {2, 3})},
                      {"bias", Tensor::from_values({0.5, -1}, {2})}});
  Tensor x = Tensor::from_values({1, 0, -1, 2, 1, 0}, {2, 3});
  // y = x (W * 0.5/sqrt(3))^T + b * 0.5; W x per row: [-2, -1.5], [4, -2].
  const double g = 0.5 / std::sqrt(3.0);
  expect_near(fc(x).to_double_vector(), {-2 * g + 0.25, -1.5 * g - 0.5, 4 * g + 0.25, -2 * g - 0.5}, 1e-6);
  // float64 input: the parameters are cast to it.
  Tensor y64 = fc(Tensor::from_values({1, 0, -1}, {1, 3}, DType::f64));
  EXPECT_EQ(y64.dtype(), DType::f64);
  EXPECT_NEAR(y64.to_double_vector()[0], -2 * g + 0.25, 1e-6);
}

TEST(EqualizedLinear, InitIsStandardNormalOverLrMultiplier) {
  Generator gen(5);
  EqualizedLinear fc(64, 64, gen, {.lr_multiplier = 0.25});
  double s = 0, s2 = 0;
  auto w = fc.weight.to_double_vector();
  for (double v : w) s += v, s2 += v * v;
  const double mean = s / w.size(), sd = std::sqrt(s2 / w.size() - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.15);  // 4096 draws of N(0, 4): the mean's sd is 0.03
  EXPECT_NEAR(sd, 4.0, 0.2);
  EXPECT_EQ(fc.bias.to_vector<float>(), std::vector<float>(64, 0.f));
  EqualizedLinear nob(4, 3, gen, {.bias = false});
  EXPECT_FALSE(nob.bias.defined());
  EXPECT_EQ(nob.named_parameters().size(), 1u);
}

TEST(EqualizedLinear, GradientsWithParametersAsInputs) {
  Generator gen(3);
  EqualizedLinear fc(3, 2, gen, {.lr_multiplier = 0.01, .bias_init = 1.0}, DType::f64);
  Tensor x = test::uniform64({4, 3}, 4);
  Tensor w = test::uniform64({2, 3}, 5, -100, 100);  // stored weights are N(0,1)/0.01
  Tensor b = test::uniform64({2}, 6, -100, 100);
  test::expect_gradients("EqualizedLinear", [&](const Tensors& in) {
    fc.weight = in[1];
    fc.bias = in[2];
    return Tensors{fc(in[0])};
  }, {x, w, b});
}

TEST(EqualizedLinear, WrongInputIsAnError) {
  Generator gen(1);
  EqualizedLinear fc(8, 4, gen, {.lr_multiplier = 0.01});
  expect_error([&] { fc(Tensor::zeros({2, 3})); }, {"EqualizedLinear(8 -> 4, lr_multiplier 0.01)", "float32[2,3]"});
  expect_error([&] { EqualizedLinear(8, 4, gen, {.lr_multiplier = 0}); }, {"lr_multiplier"});
}

TEST(Init, FansAndXavierKaimingBounds) {
  Generator gen(11);
  Tensor conv = Tensor::empty({8, 4, 3, 3});
  auto [in, out] = init::fan_in_and_fan_out(conv);
  EXPECT_EQ(in, 36);
  EXPECT_EQ(out, 72);
  init::xavier_uniform_(conv, gen, 2.0);
  const double xa = 2.0 * std::sqrt(6.0 / 108.0);
  double m = 0;
  for (double v : conv.to_double_vector()) m = std::max(m, std::abs(v));
  EXPECT_LE(m, xa);
  EXPECT_GT(m, 0.9 * xa);
  init::kaiming_uniform_(conv, gen, 0.2);
  const double kb = std::sqrt(2.0 / 1.04) * std::sqrt(3.0 / 36.0);
  m = 0;
  for (double v : conv.to_double_vector()) m = std::max(m, std::abs(v));
  EXPECT_LE(m, kb);
  EXPECT_GT(m, 0.9 * kb);
  Tensor p = Tensor::ones({3}).set_requires_grad();
  init::zeros_(p);  // works on a parameter: initialisers write under no-grad
  EXPECT_EQ(p.to_vector<float>(), std::vector<float>(3, 0.f));
  Tensor v = Tensor::empty({3});
  EXPECT_THROW(init::xavier_uniform_(v, gen), Error);  // needs 2 dims
  Tensor i64 = Tensor::zeros({2, 2}, DType::i64);
  EXPECT_THROW(init::normal_(i64, gen), Error);
}

}  // namespace
}  // namespace hf
