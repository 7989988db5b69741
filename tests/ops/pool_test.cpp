#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "framework/autograd/engine.h"
#include "framework/core/threads.h"
#include "framework/ops/arith.h"
#include "framework/ops/pool.h"
#include "framework/ops/reduce.h"
#include "framework/ops/shape.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;
using test::expect_values;

// The 4x4 ramp x[h][w] = 4h + w as [1, 1, 4, 4].
Tensor ramp(double scale = 1.0, double shift = 0.0, DType dtype = DType::f64) {
  std::vector<double> v;
  for (int i = 0; i < 16; ++i) v.push_back(scale * i + shift);
  Tensor t = Tensor::from_vector<double>(v, {1, 1, 4, 4});
  return dtype == DType::f64 ? t : to_dtype(t, dtype);
}

// The same NCHW values stored channels-last (strides H·W·C, 1, W·C, C).
Tensor channels_last(const Tensor& x) { return permute(contiguous(permute(x, {0, 2, 3, 1})), {0, 3, 1, 2}); }

bool is_channels_last(const Tensor& t) { return t.strides()[1] == 1 && t.strides()[3] == t.shape()[1]; }

double dot(const Tensor& a, const Tensor& b) { return sum(mul(a, b)).item(); }

using A2 = std::array<int64_t, 2>;

}  // namespace

// --- average pooling ---------------------------------------------------------------------------------

TEST(Pool, AvgValues) {
  // 2x2 windows of the ramp.
  expect_values(avg_pool2d(ramp(), 2), {2.5, 4.5, 10.5, 12.5});
  // Kernel 3, stride 2, padding 1: windows rows/cols {0,1} and {1,2,3}. With the padding counted every
  // divisor is 9; without it 4, 6, 6, 9.
  expect_values(avg_pool2d(ramp(), 3, 2, 1, true), {10.0 / 9, 24.0 / 9, 51.0 / 9, 10});
  expect_values(avg_pool2d(ramp(), 3, 2, 1, false), {2.5, 4, 8.5, 10});
  // Ceil mode without padding: the last window {2,3} hangs past the input; torch does not count the overhang
  // even with count_include_pad, so its divisors are 3x2, 2x3 and 2x2.
  expect_values(avg_pool2d(ramp(), 3, 2, 0, true, true), {5, 6.5, 11, 12.5});
  // Ceil mode with padding 1: a third window {3} (plus one padded row/column) per axis; the divisor counts
  // padding up to the padded edge (2 per axis at the end) but not beyond.
  expect_values(avg_pool2d(ramp(), 3, 2, 1, true, true),
                {10.0 / 9, 24.0 / 9, 10.0 / 6, 51.0 / 9, 10, 33.0 / 6, 25.0 / 6, 7, 15.0 / 4});
  expect_values(avg_pool2d(ramp(), 3, 2, 1, false, true), {2.5, 4, 5, 8.5, 10, 11, 12.5, 14, 15});
  // Per-axis kernel 1x2, stride 1x2: pairs along w.
  expect_values(avg_pool2d(ramp(), A2{1, 2}, A2{1, 2}, A2{0, 0}),
                {0.5, 2.5, 4.5, 6.5, 8.5, 10.5, 12.5, 14.5});
  EXPECT_EQ(avg_pool2d(ramp(), A2{1, 2}, A2{-1, -1}, A2{0, 0}).shape(), (Shape{1, 1, 4, 2}));
  // float32 as well.
  Tensor y32 = avg_pool2d(ramp(1, 0, DType::f32), 2);
  EXPECT_EQ(y32.dtype(), DType::f32);
  expect_values(y32, {2.5, 4.5, 10.5, 12.5}, 1e-6);
}

TEST(Pool, AvgGradients) {
  Tensor x = test::uniform64({2, 2, 5, 5}, 1);
  for (bool cip : {true, false})
    for (bool ceil_mode : {false, true}) {
      SCOPED_TRACE(std::string("cip ") + (cip ? "1" : "0") + " ceil " + (ceil_mode ? "1" : "0"));
      test::expect_gradients("avg_pool2d k3 s2 p1",
                             [=](const Tensors& in) { return Tensors{avg_pool2d(in[0], 3, 2, 1, cip, ceil_mode)}; },
                             {x});
      test::expect_gradients("avg_pool2d k2x3 s1x2 p1x1",
                             [=](const Tensors& in) {
                               return Tensors{avg_pool2d(in[0], A2{2, 3}, A2{1, 2}, A2{1, 1}, cip, ceil_mode)};
                             },
                             {x});
    }
  // The adjoint primitive on its own.
  Tensor g = test::uniform64({2, 2, 3, 3}, 2);
  test::expect_gradients("avg_pool2d_backward",
                         [](const Tensors& in) {
                           return Tensors{avg_pool2d_backward(in[0], {2, 2, 5, 5}, {3, 3}, {2, 2}, {1, 1}, false)};
                         },
                         {g});
  // Channels-last input: gradients arrive and leave in that layout.
  test::expect_gradients("avg_pool2d channels-last",
                         [](const Tensors& in) { return Tensors{avg_pool2d(channels_last(in[0]), 3, 2, 1, false)}; },
                         {x});
}

TEST(Pool, AvgAdjoint) {
  Tensor x = test::uniform64({2, 3, 5, 6}, 3, -1, 1, false);
  struct Case {
    A2 k, s, p;
    bool cip, ceil_mode;
  };
  for (const Case& c : {Case{{2, 2}, {2, 2}, {0, 0}, true, false}, Case{{3, 3}, {2, 2}, {1, 1}, true, true},
                        Case{{3, 3}, {2, 2}, {1, 1}, false, true}, Case{{3, 2}, {1, 2}, {1, 1}, false, false}}) {
    Tensor ax = avg_pool2d(x, c.k, c.s, c.p, c.cip, c.ceil_mode);
    Tensor y = test::uniform64(ax.shape(), 4, -1, 1, false);
    Tensor aty = avg_pool2d_backward(y, x.shape(), c.k, c.s, c.p, c.cip, c.ceil_mode);
    EXPECT_EQ(aty.shape(), x.shape());
    EXPECT_NEAR(dot(ax, y), dot(x, aty), 1e-12);
  }
}

TEST(Pool, AvgChannelsLast) {
  Tensor x = test::uniform64({2, 37, 5, 4}, 5, -1, 1, false);  // more channels than one channel block
  Tensor xc = channels_last(x);
  ASSERT_TRUE(is_channels_last(xc));
  Tensor a = avg_pool2d(x, 3, 2, 1, false, true), b = avg_pool2d(xc, 3, 2, 1, false, true);
  EXPECT_TRUE(is_channels_last(b));
  expect_values(b, a.to_double_vector());
  Tensor g = test::uniform64(a.shape(), 6, -1, 1, false);
  Tensor gb = avg_pool2d_backward(channels_last(g), x.shape(), {3, 3}, {2, 2}, {1, 1}, false, true);
  EXPECT_TRUE(is_channels_last(gb));
  expect_values(gb, avg_pool2d_backward(g, x.shape(), {3, 3}, {2, 2}, {1, 1}, false, true).to_double_vector());
}

// --- max pooling -------------------------------------------------------------------------------------

TEST(Pool, MaxValues) {
  expect_values(max_pool2d(ramp(), 2), {5, 7, 13, 15});
  // All values negative: the padding must act as -inf, not 0. Windows rows/cols {0,1} and {1,2,3}.
  auto [y, idx] = max_pool2d_with_indices(ramp(-1, -1), {3, 3}, {2, 2}, {1, 1});
  expect_values(y, {-1, -2, -5, -6});
  EXPECT_EQ(idx.dtype(), DType::i64);
  EXPECT_EQ(idx.to_vector<int64_t>(), (std::vector<int64_t>{0, 1, 4, 5}));
  // Ceil mode: a third window {3} per axis.
  auto [yc, ic] = max_pool2d_with_indices(ramp(), {3, 3}, {2, 2}, {1, 1}, true);
  expect_values(yc, {5, 7, 7, 13, 15, 15, 13, 15, 15});
  EXPECT_EQ(ic.to_vector<int64_t>(), (std::vector<int64_t>{5, 7, 7, 13, 15, 15, 13, 15, 15}));
  // Ties: the first maximum in window scan order wins.
  auto [yt, it] = max_pool2d_with_indices(Tensor::ones({1, 1, 4, 4}, DType::f64), {2, 2}, {2, 2}, {0, 0});
  EXPECT_EQ(it.to_vector<int64_t>(), (std::vector<int64_t>{0, 2, 8, 10}));
  // Overlapping windows (stride 1) on a pattern with its maximum inside.
  Tensor p = Tensor::from_values({1, 9, 2, 3, 4, 5, 8, 7, 6}, {1, 1, 3, 3}, DType::f64);
  auto [yp, ip] = max_pool2d_with_indices(p, {2, 2}, {1, 1}, {0, 0});
  expect_values(yp, {9, 9, 8, 7});
  EXPECT_EQ(ip.to_vector<int64_t>(), (std::vector<int64_t>{1, 1, 6, 7}));
  // NaN propagates.
  Tensor n = Tensor::from_values({1, std::nan(""), 2, 3}, {1, 1, 2, 2}, DType::f64);
  EXPECT_TRUE(std::isnan(max_pool2d(n, 2).item()));
  expect_values(max_pool2d(ramp(1, 0, DType::f32), 2), {5, 7, 13, 15}, 0);
}

TEST(Pool, MaxGradients) {
  // Distinct random values, so no window has a tie.
  Tensor x = test::uniform64({2, 2, 5, 5}, 7);
  test::expect_gradients("max_pool2d k2", [](const Tensors& in) { return Tensors{max_pool2d(in[0], 2)}; }, {x});
  test::expect_gradients("max_pool2d k3 s2 p1 ceil",
                         [](const Tensors& in) { return Tensors{max_pool2d(in[0], 3, 2, 1, true)}; }, {x});
  test::expect_gradients("max_pool2d k2x3 s1",
                         [](const Tensors& in) { return Tensors{max_pool2d(in[0], A2{2, 3}, A2{1, 1}, A2{1, 1})}; },
                         {x});
  test::expect_gradients("max_pool2d channels-last",
                         [](const Tensors& in) { return Tensors{max_pool2d(channels_last(in[0]), 3, 2, 1)}; }, {x});
  // The two primitives of the linear pair, the indices held constant.
  Tensor idx = max_pool2d_with_indices(x.detach(), {3, 3}, {2, 2}, {1, 1}).second;
  Tensor g = test::uniform64(idx.shape(), 8);
  test::expect_gradients("max_pool2d_backward",
                         [idx](const Tensors& in) { return Tensors{max_pool2d_backward(in[0], idx, {2, 2, 5, 5})}; },
                         {g});
  test::expect_gradients("plane_gather", [idx](const Tensors& in) { return Tensors{plane_gather(in[0], idx)}; }, {x});
}

TEST(Pool, MaxAdjointAndGradientRouting) {
  Tensor x = test::uniform64({2, 3, 5, 6}, 9, -1, 1, false);
  auto [y, idx] = max_pool2d_with_indices(x, {3, 3}, {2, 2}, {1, 1}, true);
  // max pooling is plane_gather at its own indices.
  expect_values(plane_gather(x, idx), y.to_double_vector());
  Tensor g = test::uniform64(y.shape(), 10, -1, 1, false);
  Tensor atg = max_pool2d_backward(g, idx, x.shape());
  EXPECT_NEAR(dot(plane_gather(x, idx), g), dot(x, atg), 1e-12);
  // Gradient of the sum of a 2x2 max pool: one at each window's argmax.
  Tensor p = Tensor::from_values({1, 9, 2, 3, 4, 5, 8, 7, 6}, {1, 1, 3, 3}, DType::f64);
  p.set_requires_grad(true);
  Tensor gp = grad({sum(max_pool2d(p, 2, 1))}, {p})[0];
  expect_values(gp, {0, 2, 0, 0, 0, 0, 1, 1, 0});
}

TEST(Pool, MaxChannelsLast) {
  Tensor x = test::uniform64({2, 37, 5, 4}, 11, -1, 1, false);
  auto [a, ia] = max_pool2d_with_indices(x, {3, 3}, {2, 2}, {1, 1}, true);
  auto [b, ib] = max_pool2d_with_indices(channels_last(x), {3, 3}, {2, 2}, {1, 1}, true);
  EXPECT_TRUE(is_channels_last(b));
  expect_values(b, a.to_double_vector(), 0);
  EXPECT_EQ(ib.to_vector<int64_t>(), ia.to_vector<int64_t>());
  Tensor g = test::uniform64(a.shape(), 12, -1, 1, false);
  Tensor gb = max_pool2d_backward(channels_last(g), ib, x.shape());
  EXPECT_TRUE(is_channels_last(gb));
  expect_values(gb, max_pool2d_backward(g, ia, x.shape()).to_double_vector(), 0);
}

TEST(Pool, Errors) {
  Tensor x = ramp();
  expect_error([&] { avg_pool2d(x, 2, 2, 2); }, "avg_pool2d: padding 2x2 must be at most half the kernel 2x2");
  expect_error([&] { max_pool2d(x, 3, 1, 2); }, "max_pool2d: padding");
  expect_error([&] { avg_pool2d(x, 5); }, "too small");
  expect_error([&] { max_pool2d(x, 0); }, "max_pool2d: kernel must be positive");
  expect_error([&] { avg_pool2d(x, 2, 0); }, "avg_pool2d: stride must be positive");
  expect_error([&] { avg_pool2d(Tensor::zeros({4, 4}, DType::f64), 2); }, "avg_pool2d: expected a 4-D NCHW input, got float64[4,4]");
  expect_error([&] { max_pool2d(Tensor::zeros({1, 1, 4, 4}, DType::i64), 2); }, "max_pool2d: expected a floating-point");
  expect_error([&] { avg_pool2d_backward(Tensor::zeros({1, 1, 3, 3}, DType::f64), {1, 1, 4, 4}, {2, 2}, {2, 2}, {0, 0}); },
               "avg_pool2d_backward: gradient float64[1,1,3,3] does not match");
  Tensor idx = max_pool2d_with_indices(x, {2, 2}, {2, 2}, {0, 0}).second;
  Tensor g = Tensor::zeros({1, 1, 2, 2}, DType::f64);
  expect_error([&] { max_pool2d_backward(g, to_dtype(idx, DType::f64), {1, 1, 4, 4}); },
               "max_pool2d_backward: indices must be int64");
  expect_error([&] { max_pool2d_backward(g, idx, {1, 1, 2, 2}); }, "max_pool2d_backward: an index is outside");
  expect_error([&] { max_pool2d_backward(g, idx, {1, 2, 4, 4}); }, "max_pool2d_backward: input shape [1,2,4,4]");
  expect_error([&] { plane_gather(Tensor::zeros({1, 1, 2, 2}, DType::f64), idx); }, "plane_gather: an index is outside");
}

TEST(Pool, SameResultForAnyThreadCount) {
  // Big enough to run in parallel: planes are split across threads, each plane summed by one thread.
  Tensor x = test::uniform64({4, 8, 32, 32}, 13, -1, 1, false);
  Tensor g = test::uniform64({4, 8, 32, 32}, 14, -1, 1, false);
  Tensor idx = max_pool2d_with_indices(x, {3, 3}, {1, 1}, {1, 1}).second;
  auto run = [&] {
    return std::vector<std::vector<double>>{
        avg_pool2d(x, 3, 1, 1, false).to_double_vector(),
        avg_pool2d_backward(g, x.shape(), {3, 3}, {1, 1}, {1, 1}, false).to_double_vector(),
        max_pool2d(channels_last(x), 3, 1, 1).to_double_vector(),
        max_pool2d_backward(g, idx, x.shape()).to_double_vector()};
  };
  test::expect_same_for_1_and_4_threads(run);
}

}  // namespace hf
