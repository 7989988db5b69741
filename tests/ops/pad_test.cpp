#include <gtest/gtest.h>

#include <string>

#include "framework/autograd/engine.h"
#include "framework/ops/arith.h"
#include "framework/ops/pad.h"
#include "framework/ops/reduce.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;

std::vector<double> vals(const Tensor& t) { return t.to_double_vector(); }
using V = std::vector<double>;

// x = [[1, 2, 3], [4, 5, 6]]; expected values are torch.nn.functional.pad's for the same arguments.
Tensor example() { return Tensor::from_values({1, 2, 3, 4, 5, 6}, {2, 3}, DType::f64); }

TEST(Pad, ConstantMatchesTorch) {
  // F.pad(x, (1, 0, 0, 1))
  Tensor z = pad(example(), {1, 0, 0, 1});
  EXPECT_EQ(z.shape(), (Shape{3, 4}));
  EXPECT_EQ(vals(z), (V{0, 1, 2, 3, 0, 4, 5, 6, 0, 0, 0, 0}));
  // F.pad(x, (1, 0, 0, 1), value=7)
  Tensor s = pad(example(), {1, 0, 0, 1}, PadMode::zeros, 7.0);
  EXPECT_EQ(vals(s), (V{7, 1, 2, 3, 7, 4, 5, 6, 7, 7, 7, 7}));
  // F.pad(x, (0, 2)): only the last dimension.
  EXPECT_EQ(vals(pad(example(), {0, 2})), (V{1, 2, 3, 0, 0, 4, 5, 6, 0, 0}));
  EXPECT_EQ(vals(pad(Tensor::from_values({1, 2}, {2}, DType::f32), {2, 1}, PadMode::zeros, -1)),
            (V{-1, -1, 1, 2, -1}));
}

TEST(Pad, ReflectMatchesTorch) {
  // F.pad(x, (2, 1), mode='reflect')
  Tensor r = pad(example(), {2, 1}, PadMode::reflect);
  EXPECT_EQ(r.shape(), (Shape{2, 6}));
  EXPECT_EQ(vals(r), (V{3, 2, 1, 2, 3, 2, 6, 5, 4, 5, 6, 5}));
  // F.pad(x[None], (1, 1, 1, 1), mode='reflect')[0]
  Tensor r2 = pad(example(), {1, 1, 1, 1}, PadMode::reflect);
  EXPECT_EQ(r2.shape(), (Shape{4, 5}));
  EXPECT_EQ(vals(r2), (V{5, 4, 5, 6, 5,  //
                         2, 1, 2, 3, 2,  //
                         5, 4, 5, 6, 5,  //
                         2, 1, 2, 3, 2}));
}

TEST(Pad, ReplicateMatchesTorch) {
  // F.pad(x, (2, 1), mode='replicate')
  Tensor r = pad(example(), {2, 1}, PadMode::replicate);
  EXPECT_EQ(vals(r), (V{1, 1, 1, 2, 3, 3, 4, 4, 4, 5, 6, 6}));
  // F.pad(x[None], (0, 1, 2, 0), mode='replicate')[0]
  Tensor r2 = pad(example(), {0, 1, 2, 0}, PadMode::replicate);
  EXPECT_EQ(r2.shape(), (Shape{4, 4}));
  EXPECT_EQ(vals(r2), (V{1, 2, 3, 3,  //
                         1, 2, 3, 3,  //
                         1, 2, 3, 3,  //
                         4, 5, 6, 6}));
}

TEST(Pad, NoPaddingAndZeroPairs) {
  Tensor x = example();
  EXPECT_EQ(pad(x, {}).storage().get(), x.storage().get());
  EXPECT_EQ(vals(pad(x, {0, 0, 0, 0}, PadMode::reflect)), vals(x));
  Tensor only_rows = pad(x, {0, 0, 1, 0}, PadMode::reflect);
  EXPECT_EQ(vals(only_rows), (V{4, 5, 6, 1, 2, 3, 4, 5, 6}));
}

TEST(Pad, Gradients) {
  Tensor x = test::uniform64({2, 3}, 1);
  test::expect_gradients("pad zeros", [](const Tensors& in) {
    Tensor y = pad(in[0], {1, 2, 1, 0});
    return Tensors{y * y};
  }, {x});
  test::expect_gradients("pad value", [](const Tensors& in) {
    Tensor y = pad(in[0], {0, 1, 2, 1}, PadMode::zeros, 0.5);
    return Tensors{y * y};
  }, {x});
  test::expect_gradients("pad reflect", [](const Tensors& in) {
    Tensor y = pad(in[0], {2, 1, 1, 1}, PadMode::reflect);
    return Tensors{y * y};
  }, {x});
  test::expect_gradients("pad replicate", [](const Tensors& in) {
    Tensor y = pad(in[0], {3, 1, 0, 2}, PadMode::replicate);
    return Tensors{y * y};
  }, {x});
  // Reflected and replicated positions send their gradient back to the source element.
  Tensor v = Tensor::from_values({1, 2, 3}, {3}, DType::f64).set_requires_grad();
  sum(pad(v, {2, 1}, PadMode::reflect)).backward();
  EXPECT_EQ(vals(v.grad()), (V{1, 3, 2}));  // [3, 2, 1, 2, 3, 2]
  Tensor w = Tensor::from_values({1, 2, 3}, {3}, DType::f64).set_requires_grad();
  sum(pad(w, {2, 1}, PadMode::replicate)).backward();
  EXPECT_EQ(vals(w.grad()), (V{3, 1, 2}));  // [1, 1, 1, 2, 3, 3]
}

TEST(Pad, Errors) {
  Tensor x = example();
  expect_error([&] { pad(x, {1}); }, {"pad", "pairs"});
  expect_error([&] { pad(x, {1, 1, 1, 1, 1, 1}); }, {"pad", "3", "float64[2,3]"});
  expect_error([&] { pad(x, {-1, 0}); }, {"pad", "negative", "dim 1"});
  expect_error([&] { pad(x, {3, 0}, PadMode::reflect); }, {"pad", "reflect", "dim 1", "size 3"});
  expect_error([&] { pad(x, {0, 0, 0, 2}, PadMode::reflect); }, {"pad", "reflect", "dim 0", "size 2"});
  expect_error([&] { pad(x, {1, 1}, PadMode::replicate, 2.0); }, {"pad", "replicate", "value"});
  expect_error([] { pad(Tensor::zeros({2, 0}, DType::f64), {1, 0}, PadMode::replicate); }, {"pad", "empty", "dim 1"});
}

}  // namespace
}  // namespace hf
