#include <gtest/gtest.h>

#include <string>

#include "framework/autograd/engine.h"
#include "framework/ops/arith.h"
#include "framework/ops/concat.h"
#include "framework/ops/shape.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;
using test::t64;

std::vector<double> vals(const Tensor& t) { return t.to_double_vector(); }
using V = std::vector<double>;

TEST(Concat, Values) {
  Tensor a = t64({1, 2, 3, 4}, {2, 2});
  Tensor b = t64({5, 6}, {2, 1});
  Tensor c = concat({a, b}, 1);
  EXPECT_EQ(c.shape(), (Shape{2, 3}));
  EXPECT_EQ(vals(c), (V{1, 2, 5, 3, 4, 6}));
  EXPECT_EQ(vals(concat({a, b}, -1)), vals(c));
  Tensor r = concat({a, t64({7, 8}, {1, 2}), a}, 0);
  EXPECT_EQ(r.shape(), (Shape{5, 2}));
  EXPECT_EQ(vals(r), (V{1, 2, 3, 4, 7, 8, 1, 2, 3, 4}));
  // Strided inputs, an empty part, one input, and non-float dtypes.
  EXPECT_EQ(vals(concat({transpose(a, 0, 1), Tensor::zeros({0, 2}, DType::f64)}, 0)), (V{1, 3, 2, 4}));
  EXPECT_EQ(vals(concat({a}, 0)), vals(a));
  Tensor i = concat({Tensor::from_vector<int64_t>({1, 2}, {2}), Tensor::from_vector<int64_t>({3}, {1})}, 0);
  EXPECT_EQ(i.to_vector<int64_t>(), (std::vector<int64_t>{1, 2, 3}));
}

TEST(Concat, KeepsTheInputsSharedMemoryOrder) {
  // Channels-last [1, C, 2, 3] views (NHWC storage): the result is channels-last too, with the same values.
  auto nhwc = [](int64_t c, double base) {
    std::vector<double> v;
    for (int64_t i = 0; i < 6 * c; ++i) v.push_back(base + static_cast<double>(i));
    return permute(t64(v, {1, 2, 3, c}), {0, 3, 1, 2});
  };
  const Tensor a = nhwc(2, 0), b = nhwc(3, 100);
  const Tensor c = concat({a, b}, 1);
  EXPECT_EQ(c.shape(), (Shape{1, 5, 2, 3}));
  EXPECT_EQ(c.strides(), (Shape{30, 1, 15, 5}));
  EXPECT_EQ(vals(c), vals(concat({a.contiguous_copy(), b.contiguous_copy()}, 1)));
  // Mixed orders: row-major.
  const Tensor m = concat({a, b.contiguous_copy()}, 1);
  EXPECT_TRUE(m.is_contiguous());
  EXPECT_EQ(vals(m), vals(c));
}

TEST(Concat, Gradients) {
  test::expect_gradients("concat axis 1", [](const Tensors& in) {
    Tensor c = concat({in[0], in[1], in[2]}, 1);
    return Tensors{c * c};
  }, {test::uniform64({2, 1}, 1), test::uniform64({2, 3}, 2), test::uniform64({2, 2}, 3)});
  test::expect_gradients("concat axis 0 repeated input", [](const Tensors& in) {
    return Tensors{concat({in[0], in[1] * in[0], in[0]}, -2)};
  }, {test::uniform64({1, 3}, 4), test::uniform64({1, 3}, 5)});
  // Only inputs that need a gradient get one.
  Tensor a = test::uniform64({2}, 6);
  Tensor b = test::uniform64({3}, 7, -1, 1, false);
  Tensor g = grad({concat({a, b}, 0)}, {a}, {t64({1, 2, 3, 4, 5}, {5})})[0];
  EXPECT_EQ(vals(g), (V{1, 2}));
}

TEST(Concat, Errors) {
  Tensor a = Tensor::zeros({2, 2}, DType::f64);
  expect_error([] { concat({}, 0); }, {"concat", "no tensors"});
  expect_error([&] { concat({a, Tensor::zeros({3, 3}, DType::f64)}, 1); },
               {"concat", "tensor 1", "float64[3,3]", "float64[2,2]", "axis 1"});
  expect_error([&] { concat({a, Tensor::zeros({2}, DType::f64)}, 0); }, {"concat", "tensor 1", "float64[2]"});
  expect_error([&] { concat({a, Tensor::zeros({2, 2}, DType::f32)}, 0); }, {"concat", "tensor 1", "float32[2,2]", "dtype"});
  expect_error([&] { concat({a, a}, 2); }, {"concat", "axis 2"});
  expect_error([] { concat({Tensor::scalar(1.0), Tensor::scalar(2.0)}, 0); }, {"concat", "0-d"});
  expect_error([&] { concat({a, Tensor()}, 0); }, {"concat", "tensor 1", "undefined"});
}

TEST(Stack, ValuesGradientsErrors) {
  Tensor a = t64({1, 2, 3}, {3});
  Tensor b = t64({4, 5, 6}, {3});
  Tensor s0 = stack({a, b}, 0);
  EXPECT_EQ(s0.shape(), (Shape{2, 3}));
  EXPECT_EQ(vals(s0), (V{1, 2, 3, 4, 5, 6}));
  Tensor s1 = stack({a, b}, -1);
  EXPECT_EQ(s1.shape(), (Shape{3, 2}));
  EXPECT_EQ(vals(s1), (V{1, 4, 2, 5, 3, 6}));
  Tensor sc = stack({Tensor::scalar(1.0, DType::f64), Tensor::scalar(2.0, DType::f64)}, 0);
  EXPECT_EQ(sc.shape(), (Shape{2}));
  EXPECT_EQ(vals(sc), (V{1, 2}));
  test::expect_gradients("stack", [](const Tensors& in) {
    Tensor s = stack({in[0], in[1]}, 1);
    return Tensors{s * s};
  }, {test::uniform64({2, 2}, 8), test::uniform64({2, 2}, 9)});
  expect_error([&] { stack({a, t64({1, 2}, {2})}, 0); }, {"stack", "tensor 1", "float64[2]", "float64[3]"});
  expect_error([&] { stack({a, b}, 2); }, {"stack", "axis 2"});
  expect_error([] { stack({}, 0); }, {"stack", "no tensors"});
}

}  // namespace
}  // namespace hf
