#include "framework/ops/norm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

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

// x: [N=2, C=2, L=2]; channel 0 holds 1, 3 | 5, 7 (mean 4, biased var 5), channel 1 holds 0, 0 | 2, 2 (mean 1, var 1).
Tensor bn_input() { return t64({1, 3, 0, 0, 5, 7, 2, 2}, {2, 2, 2}); }

TEST(BatchNorm, TrainingValuesAndRunningStats) {
  Tensor rm = t64({0, 0}, {2}), rv = t64({1, 1}, {2});
  Tensor w = t64({2, 3}, {2}), b = t64({0.5, -1}, {2});
  Tensor y = batch_norm(bn_input(), rm, rv, w, b, true, 0.1, 0.0);
  EXPECT_EQ(y.shape(), (Shape{2, 2, 2}));
  const double s5 = std::sqrt(5.0);
  test::expect_values(y, {2 * -3 / s5 + 0.5, 2 * -1 / s5 + 0.5, -4, -4, 2 * 1 / s5 + 0.5, 2 * 3 / s5 + 0.5, 2, 2});
  // Running stats: mean (1 - 0.1) * 0 + 0.1 * batch mean; variance with the unbiased batch variance (20/3, 4/3).
  test::expect_values(rm, {0.4, 0.1});
  test::expect_values(rv, {0.9 + 0.1 * 20.0 / 3.0, 0.9 + 0.1 * 4.0 / 3.0});
  EXPECT_FALSE(rm.requires_grad());
  // No affine, no running stats, default eps.
  Tensor plain = batch_norm(bn_input(), Tensor(), Tensor(), Tensor(), Tensor(), true);
  const double d0 = std::sqrt(5.0 + 1e-5), d1 = std::sqrt(1.0 + 1e-5);
  test::expect_values(plain, {-3 / d0, -1 / d0, -1 / d1, -1 / d1, 1 / d0, 3 / d0, 1 / d1, 1 / d1});
}

TEST(BatchNorm, EvalUsesRunningStats) {
  Tensor rm = t64({1, -1}, {2}), rv = t64({4, 0.25}, {2});
  Tensor w = t64({2, 3}, {2}), b = t64({0.5, -1}, {2});
  Tensor y = batch_norm(bn_input(), rm, rv, w, b, false, 0.1, 0.0);
  // ch0: (x - 1) / 2 * 2 + 0.5 = x - 0.5; ch1: (x + 1) / 0.5 * 3 - 1 = 6x + 5.
  test::expect_values(y, {0.5, 2.5, 5, 5, 4.5, 6.5, 17, 17});
  test::expect_values(rm, {1, -1});  // untouched
  test::expect_values(rv, {4, 0.25});
  Tensor noaffine = batch_norm(bn_input(), rm, rv, Tensor(), Tensor(), false, 0.1, 0.0);
  test::expect_values(noaffine, {0, 1, 2, 2, 2, 3, 6, 6});
}

TEST(BatchNorm, FourDimensionalAndStridedInput) {
  Tensor x = test::uniform64({3, 2, 2, 3}, 5, -1, 1, false);
  Tensor w = test::uniform64({2}, 6, 0.5, 1.5, false), b = test::uniform64({2}, 7, -1, 1, false);
  Tensor y = batch_norm(x, Tensor(), Tensor(), w, b, true);
  // Per channel the output has mean bias and biased variance weight^2 * var / (var + eps).
  Tensor m = mean(y, {0, 2, 3});
  test::expect_values(m, b.to_double_vector(), 1e-12);
  // A channels-last view of the same values gives the same result.
  Tensor cl = contiguous(permute(x, {0, 2, 3, 1}));
  Tensor xv = permute(cl, {0, 3, 1, 2});
  ASSERT_FALSE(xv.is_contiguous());
  test::expect_values(batch_norm(xv, Tensor(), Tensor(), w, b, true), y.to_double_vector(), 1e-12);
  // float32 works too.
  Tensor y32 = batch_norm(to_dtype(x, DType::f32), Tensor(), Tensor(), to_dtype(w, DType::f32),
                          to_dtype(b, DType::f32), true);
  EXPECT_EQ(y32.dtype(), DType::f32);
  test::expect_values(y32, y.to_double_vector(), 1e-5);
}

TEST(BatchNorm, Gradients) {
  Tensor x = test::uniform64({3, 2, 2, 2}, 1);
  Tensor w = test::uniform64({2}, 2, 0.5, 1.5), b = test::uniform64({2}, 3);
  test::expect_gradients("batch_norm train affine",
                         [](const Tensors& in) {
                           return Tensors{batch_norm(in[0], Tensor(), Tensor(), in[1], in[2], true)};
                         },
                         {x, w, b});
  Tensor rm = t64({0.1, -0.2}, {2}), rv = t64({1, 2}, {2});
  test::expect_gradients("batch_norm train with running stats, no affine",
                         [rm, rv](const Tensors& in) {
                           return Tensors{batch_norm(in[0], rm, rv, Tensor(), Tensor(), true, 0.3)};
                         },
                         {x});
  Tensor erm = test::uniform64({2}, 4), erv = test::uniform64({2}, 5, 0.5, 1.5);
  test::expect_gradients("batch_norm eval (grads to the stats too)",
                         [](const Tensors& in) {
                           return Tensors{batch_norm(in[0], in[1], in[2], in[3], in[4], false)};
                         },
                         {x, erm, erv, w, b});
  Tensor x3 = test::uniform64({4, 3}, 8);
  Tensor w3 = test::uniform64({3}, 9, 0.5, 1.5);
  test::expect_gradients("batch_norm [N, C] weight only",
                         [](const Tensors& in) {
                           return Tensors{batch_norm(in[0], Tensor(), Tensor(), in[1], Tensor(), true)};
                         },
                         {x3, w3});
}

TEST(BatchNorm, Errors) {
  Tensor x = bn_input();
  Tensor c2 = t64({1, 1}, {2}), c3 = t64({1, 1, 1}, {3});
  expect_error([&] { batch_norm(x, Tensor(), Tensor(), c3, Tensor(), true); },
               {"batch_norm", "weight", "float64[3]", "2 channels", "float64[2,2,2]"});
  expect_error([&] { batch_norm(x, Tensor(), Tensor(), Tensor(), c3, true); }, {"batch_norm", "bias", "float64[3]"});
  expect_error([&] { batch_norm(x, c3, c2, Tensor(), Tensor(), true); }, {"batch_norm", "running_mean", "float64[3]"});
  expect_error([&] { batch_norm(x, c2, c3, Tensor(), Tensor(), false); }, {"batch_norm", "running_var", "float64[3]"});
  expect_error([&] { batch_norm(x, c2, Tensor(), Tensor(), Tensor(), true); }, {"batch_norm", "together"});
  expect_error([&] { batch_norm(x, Tensor(), Tensor(), Tensor(), Tensor(), false); },
               {"batch_norm", "evaluation", "running_mean"});
  expect_error([&] { batch_norm(t64({1, 2}, {1, 2}), Tensor(), Tensor(), Tensor(), Tensor(), true); },
               {"batch_norm", "more than 1 value per channel", "float64[1,2]"});
  expect_error([&] { batch_norm(t64({1, 2}, {2}), Tensor(), Tensor(), Tensor(), Tensor(), true); },
               {"batch_norm", "float64[2]", "[N, C, ...]"});
  expect_error([&] { batch_norm(x, Tensor(), Tensor(), Tensor::ones({2}, DType::f32), Tensor(), true); },
               {"batch_norm", "weight", "dtype"});
  expect_error([&] { batch_norm(Tensor(), Tensor(), Tensor(), Tensor(), Tensor(), true); },
               {"batch_norm", "undefined"});
}

// x: [N=2, C=2, L=4]; instance (0, 0) is 1, 2, 3, 4 (mean 2.5, biased var 1.25, unbiased 5/3).
Tensor in_input() { return t64({1, 2, 3, 4, 2, 2, 4, 4, 0, 0, 0, 4, 1, 3, 5, 7}, {2, 2, 4}); }

TEST(InstanceNorm, ValuesAndRunningStats) {
  Tensor rm = t64({0, 0}, {2}), rv = t64({1, 1}, {2});
  Tensor w = t64({2, 3}, {2}), b = t64({0.5, -1}, {2});
  Tensor y = instance_norm(in_input(), rm, rv, w, b, true, 0.1, 0.0);
  const double s125 = std::sqrt(1.25), s3 = std::sqrt(3.0), s5 = std::sqrt(5.0);
  test::expect_values(y, {2 * -1.5 / s125 + 0.5, 2 * -0.5 / s125 + 0.5, 2 * 0.5 / s125 + 0.5, 2 * 1.5 / s125 + 0.5,
                      -4, -4, 2, 2,  // (0, 1): mean 3, var 1
                      2 * -1 / s3 + 0.5, 2 * -1 / s3 + 0.5, 2 * -1 / s3 + 0.5, 2 * 3 / s3 + 0.5,  // mean 1, var 3
                      3 * -3 / s5 - 1, 3 * -1 / s5 - 1, 3 * 1 / s5 - 1, 3 * 3 / s5 - 1});       // mean 4, var 5
  // Running stats get the batch mean of the instance means (2.5, 1 | 3, 4) and unbiased variances.
  test::expect_values(rm, {0.1 * 1.75, 0.1 * 3.5});
  test::expect_values(rv, {0.9 + 0.1 * (5.0 / 3 + 4.0) / 2, 0.9 + 0.1 * (4.0 / 3 + 20.0 / 3) / 2});
  Tensor plain = instance_norm(in_input(), Tensor(), Tensor(), Tensor(), Tensor(), true, 0.1, 0.0);
  test::expect_values(slice(plain, 0, 0, 1), {-1.5 / s125, -0.5 / s125, 0.5 / s125, 1.5 / s125, -1, -1, 1, 1});
}

TEST(InstanceNorm, RunningStatsMode) {
  Tensor rm = t64({1, -1}, {2}), rv = t64({4, 0.25}, {2});
  Tensor y = instance_norm(in_input(), rm, rv, Tensor(), Tensor(), false, 0.1, 0.0);
  test::expect_values(slice(y, 0, 0, 1), {0, 0.5, 1, 1.5, 6, 6, 10, 10});
  test::expect_values(rm, {1, -1});
}

TEST(InstanceNorm, Gradients) {
  Tensor x = test::uniform64({2, 2, 2, 3}, 11);
  Tensor w = test::uniform64({2}, 12, 0.5, 1.5), b = test::uniform64({2}, 13);
  test::expect_gradients("instance_norm affine",
                         [](const Tensors& in) {
                           return Tensors{instance_norm(in[0], Tensor(), Tensor(), in[1], in[2], true)};
                         },
                         {x, w, b});
  Tensor rm = t64({0.1, -0.2}, {2}), rv = t64({1, 2}, {2});
  test::expect_gradients("instance_norm with running stats",
                         [rm, rv](const Tensors& in) {
                           return Tensors{instance_norm(in[0], rm, rv, Tensor(), Tensor(), true)};
                         },
                         {x});
  Tensor erm = test::uniform64({2}, 14), erv = test::uniform64({2}, 15, 0.5, 1.5);
  test::expect_gradients("instance_norm from running stats",
                         [](const Tensors& in) {
                           return Tensors{instance_norm(in[0], in[1], in[2], in[3], Tensor(), false)};
                         },
                         {x, erm, erv, w});
}

TEST(InstanceNorm, Errors) {
  Tensor x = in_input();
  Tensor c3 = t64({1, 1, 1}, {3});
  expect_error([&] { instance_norm(x, Tensor(), Tensor(), c3, Tensor(), true); },
               {"instance_norm", "weight", "float64[3]", "2 channels"});
  expect_error([&] { instance_norm(x, c3, c3, Tensor(), Tensor(), true); }, {"instance_norm", "running_mean"});
  expect_error([&] { instance_norm(x, Tensor(), Tensor(), Tensor(), Tensor(), false); },
               {"instance_norm", "use_input_stats", "running_mean"});
  expect_error([&] { instance_norm(t64({1, 2, 3, 4}, {2, 2, 1}), Tensor(), Tensor(), Tensor(), Tensor(), true); },
               {"instance_norm", "more than 1 spatial element", "float64[2,2,1]"});
  expect_error([&] { instance_norm(t64({1, 2, 3, 4}, {2, 2}), Tensor(), Tensor(), Tensor(), Tensor(), true); },
               {"instance_norm", "float64[2,2]", "[N, C, spatial...]"});
}

}  // namespace
}  // namespace hf
