#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "framework/autograd/engine.h"
#include "framework/autograd/grad_mode.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "framework/ops/shape.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;
using test::t64;

Tensor iota64(const Shape& s) { return reshape(Tensor::arange(shape_numel(s), DType::f64), s); }
std::vector<double> vals(const Tensor& t) { return t.to_double_vector(); }

TEST(ReduceSum, ValuesOverAxes) {
  Tensor x = iota64({2, 3, 4});
  Tensor a = sum(x, {1});
  EXPECT_EQ(a.shape(), (Shape{2, 4}));
  EXPECT_EQ(vals(a), (std::vector<double>{12, 15, 18, 21, 48, 51, 54, 57}));
  Tensor k = sum(x, {1}, true);
  EXPECT_EQ(k.shape(), (Shape{2, 1, 4}));
  EXPECT_EQ(vals(k), vals(a));
  Tensor n = sum(x, {-1});
  EXPECT_EQ(n.shape(), (Shape{2, 3}));
  EXPECT_EQ(vals(n), (std::vector<double>{6, 22, 38, 54, 70, 86}));
  Tensor two = sum(x, {2, 0});
  EXPECT_EQ(two.shape(), (Shape{3}));
  EXPECT_EQ(vals(two), (std::vector<double>{60, 92, 124}));
  EXPECT_EQ(sum(x, {0, -2}, true).shape(), (Shape{1, 1, 4}));
}

TEST(ReduceSum, AllAxesAndZeroD) {
  Tensor x = iota64({2, 3, 4});
  Tensor all = sum(x);
  EXPECT_EQ(all.dim(), 0);
  EXPECT_EQ(all.item(), 276.0);
  Tensor listed = sum(x, {0, 1, 2});
  EXPECT_EQ(listed.dim(), 0);
  EXPECT_EQ(listed.item(), 276.0);
  EXPECT_EQ(sum(x, {}, true).shape(), (Shape{1, 1, 1}));
  Tensor s = Tensor::scalar(2.5, DType::f64);
  EXPECT_EQ(sum(s).dim(), 0);
  EXPECT_EQ(sum(s).item(), 2.5);
  // An empty reduction is 0.
  EXPECT_EQ(vals(sum(Tensor::zeros({2, 0}, DType::f64), {1})), (std::vector<double>{0, 0}));
  // float32 sums in a double accumulator.
  EXPECT_FLOAT_EQ(static_cast<float>(sum(Tensor::ones({1000}, DType::f32)).item()), 1000.0f);
}

TEST(ReduceSum, Gradients) {
  Tensor x = test::uniform64({2, 3, 4}, 1);
  test::expect_gradients("sum axis 1", [](const Tensors& in) { return Tensors{sum(in[0], {1})}; }, {x});
  test::expect_gradients("sum axes -1,0 keepdim", [](const Tensors& in) { return Tensors{sum(in[0], {-1, 0}, true)}; },
                         {x});
  test::expect_gradients("sum all", [](const Tensors& in) { return Tensors{sum(in[0] * in[0])}; }, {x});
  Tensor g = test::uniform64({3, 2}, 2);
  Tensor y = sum(g * g, {0});
  y.backward(Tensor::ones({2}, DType::f64));
  EXPECT_EQ(vals(g.grad()), vals(mul(g.detach(), 2.0)));
}

// A channels-last [N, C, H, W] (a permuted NHWC block) summed over H, W and over N, H, W reads the memory in
// place (column sums); the values and gradients are those of the row-major copy.
TEST(ReduceSum, ChannelsLastColumns) {
  const Tensor nhwc = test::uniform64({2, 5, 6, 3}, 3, -1, 1, false);
  const Tensor x = permute(nhwc, {0, 3, 1, 2});
  const Tensor rm = contiguous(x);
  for (const std::vector<int64_t>& axes : {std::vector<int64_t>{2, 3}, {0, 2, 3}, {0, 2}, {3}}) {
    const std::vector<double> got = vals(sum(x, axes, true)), want = vals(sum(rm, axes, true));
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << i;
  }
  test::expect_gradients("sum channels-last over N, H, W",
                         [](const Tensors& in) { return Tensors{sum(permute(in[0], {0, 3, 1, 2}), {0, 2, 3})}; },
                         {test::uniform64({2, 3, 2, 4}, 4)});
}

TEST(ReduceSum, Errors) {
  Tensor x = iota64({2, 3});
  expect_error([&] { sum(x, {2}); }, {"sum", "axis 2"});
  expect_error([&] { sum(x, {1, -1}); }, {"sum", "repeated"});
  expect_error([&] { sum(Tensor::scalar(1.0), {0}); }, {"sum", "0-d"});
  expect_error([&] { sum(Tensor::zeros({2}, DType::i64)); }, {"sum", "int64"});
}

TEST(ReduceMean, ValuesGradientsErrors) {
  Tensor x = iota64({2, 3});
  EXPECT_EQ(vals(mean(x, {1})), (std::vector<double>{1, 4}));
  EXPECT_EQ(vals(mean(x, {0}, true)), (std::vector<double>{1.5, 2.5, 3.5}));
  EXPECT_EQ(mean(x, {0}, true).shape(), (Shape{1, 3}));
  EXPECT_EQ(mean(x).item(), 2.5);
  EXPECT_EQ(mean(x).dim(), 0);
  test::expect_gradients("mean", [](const Tensors& in) { return Tensors{mean(in[0] * in[0], {-1})}; },
                         {test::uniform64({3, 4}, 3)});
  test::expect_gradients("mean all", [](const Tensors& in) { return Tensors{mean(in[0] * in[0])}; },
                         {test::uniform64({2, 2}, 4)});
  expect_error([] { mean(Tensor::zeros({2, 0}, DType::f64), {1}); }, {"mean", "empty axis"});
}

TEST(ReduceMax, ValuesAndFirstMaximumGradient) {
  Tensor x = t64({1, 3, 3, 5, 2, 5}, {2, 3}).set_requires_grad();
  Tensor m = max(x, {1});
  EXPECT_EQ(m.shape(), (Shape{2}));
  EXPECT_EQ(vals(m), (std::vector<double>{3, 5}));
  m.backward(t64({10, 20}, {2}));
  EXPECT_EQ(vals(x.grad()), (std::vector<double>{0, 10, 0, 20, 0, 0}));

  Tensor x0 = t64({1, 3, 3, 5, 2, 5}, {2, 3}).set_requires_grad();
  Tensor m0 = max(x0, {0}, true);
  EXPECT_EQ(m0.shape(), (Shape{1, 3}));
  EXPECT_EQ(vals(m0), (std::vector<double>{5, 3, 5}));
  m0.backward(Tensor::ones({1, 3}, DType::f64));
  EXPECT_EQ(vals(x0.grad()), (std::vector<double>{0, 1, 0, 1, 0, 1}));

  Tensor xa = t64({1, 3, 3, 5, 2, 5}, {2, 3}).set_requires_grad();
  Tensor ma = max(xa);
  EXPECT_EQ(ma.dim(), 0);
  EXPECT_EQ(ma.item(), 5.0);
  ma.backward();
  EXPECT_EQ(vals(xa.grad()), (std::vector<double>{0, 0, 0, 1, 0, 0}));
}

TEST(ReduceMax, SeveralAxesNegativeAndNaN) {
  // x[i][j][k] = 12i + 4j + k, with one element raised so the maximum is not at the end.
  Tensor x = iota64({2, 3, 4});
  {
    NoGradGuard ng;
    x.data<double>()[4 * 1 + 1] = 100;  // [0][1][1]
  }
  Tensor m = max(x, {0, -1});
  EXPECT_EQ(m.shape(), (Shape{3}));
  EXPECT_EQ(vals(m), (std::vector<double>{15, 100, 23}));
  EXPECT_EQ(max(x, {-1, 0}, true).shape(), (Shape{1, 3, 1}));
  EXPECT_EQ(max(Tensor::scalar(-2.0, DType::f64)).item(), -2.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(max(Tensor::from_values({1, nan, 3}, {3}, DType::f64)).item()));
  EXPECT_EQ(max(Tensor::from_values({-1, 4, 3}, {3}, DType::f32)).item(), 4.0);
}

TEST(ReduceMax, GradientsAndErrors) {
  test::expect_gradients("max axis 1", [](const Tensors& in) { return Tensors{max(in[0], {1})}; },
                         {test::uniform64({3, 4}, 5)});
  test::expect_gradients("max axes 0,2 keepdim", [](const Tensors& in) { return Tensors{max(in[0] * in[0], {0, 2}, true)}; },
                         {test::away_from_zero64({2, 3, 2}, 6)});
  test::expect_gradients("max all", [](const Tensors& in) { return Tensors{max(in[0])}; },
                         {test::uniform64({2, 3}, 7)});
  expect_error([] { max(Tensor::zeros({2, 0}, DType::f64), {1}); }, {"max", "empty axis"});
  expect_error([] { max(Tensor::zeros({2, 3}, DType::f64), {3}); }, {"max", "axis 3"});
  expect_error([] { max(Tensor::zeros({2}, DType::i64)); }, {"max", "int64"});
}

TEST(ReduceVar, ValuesGradientsErrors) {
  Tensor x = t64({1, 2, 3, 4, 2, 2, 2, 6}, {2, 4});
  Tensor v = var(x, {1});
  EXPECT_EQ(v.shape(), (Shape{2}));
  EXPECT_NEAR(vals(v)[0], 5.0 / 3.0, 1e-12);
  EXPECT_NEAR(vals(v)[1], 4.0, 1e-12);
  Tensor p = var(x, {-1}, true, 0);
  EXPECT_EQ(p.shape(), (Shape{2, 1}));
  EXPECT_NEAR(vals(p)[0], 1.25, 1e-12);
  EXPECT_NEAR(vals(p)[1], 3.0, 1e-12);
  Tensor c = var(x, {0});
  EXPECT_EQ(vals(c), (std::vector<double>{0.5, 0, 0.5, 2}));
  EXPECT_NEAR(var(x, {}).item(), 2.5, 1e-12);  // mean 2.75, squared deviations sum to 17.5, over 7
  test::expect_gradients("var", [](const Tensors& in) { return Tensors{var(in[0], {1})}; }, {test::uniform64({2, 4}, 8)});
  test::expect_gradients("var keepdim pop", [](const Tensors& in) { return Tensors{var(in[0], {0, -1}, true, 0)}; },
                         {test::uniform64({3, 2, 2}, 9)});
  expect_error([] { var(Tensor::zeros({3, 1}, DType::f64), {1}); }, {"var", "degrees of freedom"});
}

}  // namespace
}  // namespace hf
