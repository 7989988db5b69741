#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "framework/autograd/engine.h"
#include "framework/ops/activation.h"
#include "framework/ops/arith.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/reduce.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;
using test::expect_values;

Tensor sample64() { return Tensor::from_values({-1.5, -0.5, 0.25, 2.0}, {2, 2}, DType::f64); }
Tensor sample32() { return Tensor::from_values({-1.5, -0.5, 0.25, 2.0}, {2, 2}, DType::f32); }

}  // namespace

TEST(Activation, ReluValues) {
  expect_values(relu(sample64()), {0, 0, 0.25, 2.0});
  Tensor y = relu(sample32());
  EXPECT_EQ(y.dtype(), DType::f32);
  expect_values(y, {0, 0, 0.25, 2.0}, 1e-7);
}

TEST(Activation, LeakyReluValues) {
  expect_values(leaky_relu(sample64()), {-0.015, -0.005, 0.25, 2.0});
  expect_values(leaky_relu(sample64(), 0.2), {-0.3, -0.1, 0.25, 2.0});
  expect_values(leaky_relu(sample32(), 0.2), {-0.3, -0.1, 0.25, 2.0}, 1e-7);
}

TEST(Activation, EluValues) {
  expect_values(elu(sample64()), {-0.7768698398515702, -0.3934693402873666, 0.25, 2.0});
  expect_values(elu(sample64(), 0.5), {-0.3884349199257851, -0.1967346701436833, 0.25, 2.0});
  expect_values(elu(sample32()), {-0.7768698398515702, -0.3934693402873666, 0.25, 2.0}, 1e-6);
}

TEST(Activation, TanhValues) {
  const std::vector<double> want{-0.9051482536448664, -0.46211715726000974, 0.24491866240370913, 0.9640275800758169};
  expect_values(tanh(sample64()), want);
  expect_values(tanh(sample32()), want, 1e-6);
}

TEST(Activation, SigmoidValues) {
  const std::vector<double> want{0.18242552380635635, 0.3775406687981454, 0.5621765008857981, 0.8807970779778823};
  expect_values(sigmoid(sample64()), want);
  expect_values(sigmoid(sample32()), want, 1e-6);
  // Far tails: no overflow, exact limits.
  Tensor far = Tensor::from_values({-800, 800}, {2}, DType::f64);
  expect_values(sigmoid(far), {0.0, 1.0});
}

TEST(Activation, SoftplusValues) {
  expect_values(softplus(sample64()), {0.2014132779827524, 0.4740769841801067, 0.8259394198788436, 2.1269280110429727});
  expect_values(softplus(sample64(), 2.0),
                {0.02429367578687103, 0.15663084375911143, 0.48703849209005334, 2.0090749639589047});
  expect_values(softplus(sample32()), {0.2014132779827524, 0.4740769841801067, 0.8259394198788436, 2.1269280110429727},
                1e-6);
  // Linear above the threshold; stable (no overflow, no underflow to 0 too early) far out.
  Tensor far = Tensor::from_values({25.0, 1000.0, -30.0, -1000.0}, {4}, DType::f64);
  std::vector<double> got = softplus(far).to_double_vector();
  EXPECT_EQ(got[0], 25.0);
  EXPECT_EQ(got[1], 1000.0);
  EXPECT_NEAR(got[2], 9.357622968839737e-14, 1e-27);
  EXPECT_EQ(got[3], 0.0);
  // The threshold applies to beta * x: 15 * 2 = 30 > 20.
  EXPECT_EQ(softplus(Tensor::from_values({15.0}, {1}, DType::f64), 2.0).item(), 15.0);
}

TEST(Activation, ReluGradientValues) {
  Tensor x = Tensor::from_values({-1.0, 2.0, -3.0, 0.5}, {4}, DType::f64).set_requires_grad();
  sum(relu(x) * 3.0).backward();
  expect_values(x.grad(), {0, 3, 0, 3});
  Tensor z = Tensor::from_values({-1.0, 2.0}, {2}, DType::f64).set_requires_grad();
  sum(leaky_relu(z, 0.1)).backward();
  expect_values(z.grad(), {0.1, 1.0});
}

TEST(Activation, FlatSidesStopInfiniteGradients) {
  // The flat side of relu passes exactly 0, even for an infinite incoming gradient; elu is finite at +inf.
  const double inf = std::numeric_limits<double>::infinity();
  Tensor x = Tensor::from_values({-1.0, 2.0}, {2}, DType::f64).set_requires_grad();
  Tensor g = grad({relu(x)}, {x}, {Tensor::full({2}, inf, DType::f64)})[0];
  expect_values(g, {0.0, inf});
  Tensor z = Tensor::from_values({inf, -1.0}, {2}, DType::f64).set_requires_grad();
  expect_values(grad({sum(elu(z))}, {z})[0], {1.0, std::exp(-1.0)});
  expect_values(grad({sum(softplus(z))}, {z})[0], {1.0, 1.0 / (1.0 + std::exp(1.0))});
}

TEST(Activation, Gradients) {
  Tensor x = test::away_from_zero64({2, 3}, 1, 0.1, 2.0);
  test::expect_gradients("relu", [](const Tensors& v) { return Tensors{relu(v[0])}; }, {x});
  test::expect_gradients("leaky_relu", [](const Tensors& v) { return Tensors{leaky_relu(v[0], 0.2)}; }, {x});
  test::expect_gradients("elu", [](const Tensors& v) { return Tensors{elu(v[0])}; }, {x});
  test::expect_gradients("elu alpha", [](const Tensors& v) { return Tensors{elu(v[0], 0.7)}; }, {x});
  test::expect_gradients("tanh", [](const Tensors& v) { return Tensors{tanh(v[0])}; }, {x});
  test::expect_gradients("sigmoid", [](const Tensors& v) { return Tensors{sigmoid(v[0])}; }, {x});
  test::expect_gradients("softplus", [](const Tensors& v) { return Tensors{softplus(v[0])}; }, {x});
  test::expect_gradients("softplus beta", [](const Tensors& v) { return Tensors{softplus(v[0], 3.0, 2.5)}; }, {x});
  // Composite, so the second derivative of each one meets a nonconstant incoming gradient.
  test::expect_gradients("tanh(sigmoid) * elu",
                         [](const Tensors& v) { return Tensors{tanh(sigmoid(v[0])) * elu(v[0])}; }, {x});
}

TEST(Activation, PreluValuesAndGradients) {
  // torch.nn.PReLU: x where x > 0, weight[c] x elsewhere, one slope a channel (or one for all).
  const Tensor x = Tensor::from_values({-2.0, 3.0, -1.0, 0.5}, {1, 2, 2, 1}, DType::f64);
  expect_values(prelu(x, Tensor::from_values({0.25, 0.5}, {2}, DType::f64)), {-0.5, 3.0, -0.5, 0.5});
  expect_values(prelu(x, Tensor::from_values({0.1}, {1}, DType::f64)), {-0.2, 3.0, -0.1, 0.5});
  Tensor v = test::away_from_zero64({2, 3, 2, 2}, 3, 0.1, 2.0);
  Tensor w = test::uniform64({3}, 4, 0.05, 0.5);
  test::expect_gradients("prelu", [](const Tensors& t) { return Tensors{prelu(t[0], t[1])}; }, {v, w});
  test::expect_gradients("prelu(x)^2 (second order through both inputs)",
                         [](const Tensors& t) { return Tensors{square(prelu(t[0], t[1]))}; }, {v, w});
  expect_error([&] { prelu(v, Tensor::zeros({2}, DType::f64)); }, {"prelu", "[1] or [C]"});
}

TEST(Activation, SoftplusLinearSideGradient) {
  // beta * x above the threshold: gradient exactly 1, second derivative 0.
  Tensor x = test::uniform64({4}, 2, 25.0, 30.0);
  test::expect_gradients("softplus linear", [](const Tensors& v) { return Tensors{softplus(v[0])}; }, {x});
  sum(softplus(x)).backward();
  expect_values(x.grad(), {1, 1, 1, 1});
}

TEST(Activation, BadInputs) {
  Tensor ints = Tensor::zeros({2}, DType::i64);
  expect_error([&] { relu(ints); }, "relu");
  expect_error([&] { leaky_relu(ints); }, "leaky_relu");
  expect_error([&] { elu(ints); }, "elu");
  expect_error([&] { tanh(ints); }, "tanh");
  expect_error([&] { sigmoid(ints); }, "sigmoid");
  expect_error([&] { softplus(ints); }, "softplus");
  expect_error([&] { softplus(sample64(), 0.0); }, "softplus");
  expect_error([&] { relu(Tensor()); }, "relu");
}

}  // namespace hf
