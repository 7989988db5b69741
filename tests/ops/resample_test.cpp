#include <gtest/gtest.h>

#include <cmath>

#include "framework/autograd/engine.h"
#include "framework/core/threads.h"
#include "framework/core/rng.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "framework/ops/resample.h"
#include "framework/ops/shape.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;
using test::expect_values;

// The 4x4 ramp x[h][w] = 4h + w as [1, 1, 4, 4].
Tensor ramp(DType dtype = DType::f64) {
  std::vector<double> v;
  for (int i = 0; i < 16; ++i) v.push_back(i);
  Tensor t = Tensor::from_vector<double>(v, {1, 1, 4, 4});
  return dtype == DType::f64 ? t : to_dtype(t, dtype);
}

Tensor channels_last(const Tensor& x) { return permute(contiguous(permute(x, {0, 2, 3, 1})), {0, 3, 1, 2}); }
bool is_channels_last(const Tensor& t) { return t.strides()[1] == 1 && t.strides()[3] == t.shape()[1]; }
double dot(const Tensor& a, const Tensor& b) { return sum(mul(a, b)).item(); }

// y[i][j] = sum_p sum_q R[i][p] X[p][q] C[j][q]: a separable map written as its two 1-D matrices.
std::vector<double> separable(const std::vector<std::vector<double>>& R, const std::vector<std::vector<double>>& X,
                              const std::vector<std::vector<double>>& C) {
  std::vector<double> out;
  for (const auto& r : R)
    for (const auto& c : C) {
      double s = 0;
      for (size_t p = 0; p < r.size(); ++p)
        for (size_t q = 0; q < c.size(); ++q) s += r[p] * X[p][q] * c[q];
      out.push_back(s);
    }
  return out;
}

const std::vector<std::vector<double>> kRamp{{0, 1, 2, 3}, {4, 5, 6, 7}, {8, 9, 10, 11}, {12, 13, 14, 15}};

// The adjoint of upfirdn2d written out as StyleGAN2-ADA's backward does it.
Tensor upfirdn2d_adjoint(const Tensor& y, const Tensor& f, const Upfirdn2dParams& p, const Shape& x_shape) {
  const int64_t fw = f.dim() == 1 ? f.shape()[0] : f.shape()[1], fh = f.shape()[0];
  const int64_t ih = x_shape[2], iw = x_shape[3], oh = y.shape()[2], ow = y.shape()[3];
  Upfirdn2dParams q;
  q.upx = p.downx;
  q.upy = p.downy;
  q.downx = p.upx;
  q.downy = p.upy;
  q.padx0 = fw - p.padx0 - 1;
  q.padx1 = iw * p.upx - ow * p.downx + p.padx0 - p.upx + 1;
  q.pady0 = fh - p.pady0 - 1;
  q.pady1 = ih * p.upy - oh * p.downy + p.pady0 - p.upy + 1;
  q.flip_filter = !p.flip_filter;
  q.gain = p.gain;
  return upfirdn2d(y, f, q);
}

Upfirdn2dParams params(int64_t up, int64_t down, std::array<int64_t, 4> pad, bool flip = false, double gain = 1) {
  Upfirdn2dParams p;
  p.upx = p.upy = up;
  p.downx = p.downy = down;
  p.padx0 = pad[0];
  p.padx1 = pad[1];
  p.pady0 = pad[2];
  p.pady1 = pad[3];
  p.flip_filter = flip;
  p.gain = gain;
  return p;
}

// A literal transcription of StyleGAN2-ADA's _upfirdn2d_ref on one plane: insert zeros, pad, crop, correlate
// with the (flipped unless flip_filter) filter times gain, keep every down-th sample.
std::vector<double> upfirdn2d_literal(const std::vector<double>& x, int64_t H, int64_t W, const std::vector<double>& f,
                                      int64_t fh, int64_t fw, const Upfirdn2dParams& p, int64_t& Ho, int64_t& Wo) {
  const int64_t Hu = H * p.upy, Wu = W * p.upx;
  std::vector<double> u(static_cast<size_t>(Hu * Wu), 0.0);
  for (int64_t h = 0; h < H; ++h)
    for (int64_t w = 0; w < W; ++w) u[(h * p.upy) * Wu + w * p.upx] = x[h * W + w];
  const int64_t H1 = Hu + std::max<int64_t>(p.pady0, 0) + std::max<int64_t>(p.pady1, 0);
  const int64_t W1 = Wu + std::max<int64_t>(p.padx0, 0) + std::max<int64_t>(p.padx1, 0);
  std::vector<double> p1(static_cast<size_t>(H1 * W1), 0.0);
  for (int64_t h = 0; h < Hu; ++h)
    for (int64_t w = 0; w < Wu; ++w)
      p1[(h + std::max<int64_t>(p.pady0, 0)) * W1 + w + std::max<int64_t>(p.padx0, 0)] = u[h * Wu + w];
  const int64_t r0 = std::max<int64_t>(-p.pady0, 0), r1 = H1 - std::max<int64_t>(-p.pady1, 0);
  const int64_t c0 = std::max<int64_t>(-p.padx0, 0), c1 = W1 - std::max<int64_t>(-p.padx1, 0);
  const int64_t Hp = r1 - r0, Wp = c1 - c0;
  std::vector<double> wt(static_cast<size_t>(fh * fw));
  for (int64_t i = 0; i < fh; ++i)
    for (int64_t j = 0; j < fw; ++j)
      wt[i * fw + j] = p.gain * (p.flip_filter ? f[i * fw + j] : f[(fh - 1 - i) * fw + (fw - 1 - j)]);
  std::vector<double> out;
  Ho = Wo = 0;
  for (int64_t o = 0; o + fh <= Hp; o += p.downy) {
    ++Ho;
    Wo = 0;
    for (int64_t q = 0; q + fw <= Wp; q += p.downx) {
      ++Wo;
      double s = 0;
      for (int64_t i = 0; i < fh; ++i)
        for (int64_t j = 0; j < fw; ++j) s += wt[i * fw + j] * p1[(r0 + o + i) * W1 + c0 + q + j];
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace

// --- upfirdn2d -----------------------------------------------------------------------------------------

TEST(Resample, SetupFilter) {
  Tensor f = setup_filter({1, 3, 3, 1});
  EXPECT_EQ(f.shape(), (Shape{4, 4}));
  EXPECT_EQ(f.dtype(), DType::f32);
  std::vector<double> want;
  for (double a : {1, 3, 3, 1})
    for (double b : {1, 3, 3, 1}) want.push_back(a * b / 64);
  expect_values(f, want, 1e-7);
  // Separable: 1-D, normalised to sum 1; gain^(1/2) per axis; flip reverses.
  Tensor s = setup_filter({1, 2, 5}, true, true, 4.0, true, DType::f64);
  EXPECT_EQ(s.shape(), (Shape{3}));
  expect_values(s, {2 * 5.0 / 8, 2 * 2.0 / 8, 2 * 1.0 / 8});
  EXPECT_EQ(setup_filter({1, 1, 1, 1, 1, 1, 1, 1}).shape(), (Shape{8}));  // 8+ taps: separable by default
}

TEST(Resample, Upfirdn2dUpsampleValues) {
  // upsample2d with [1,3,3,1] (gain 4, padding [2,1,2,1]) is, along each axis, the map A of
  // [x0..x3] -> [.75x0, .75x0+.25x1, .25x0+.75x1, ..., .25x2+.75x3, .75x3] (zeros beyond the edges).
  const std::vector<std::vector<double>> A{{.75, 0, 0, 0},   {.75, .25, 0, 0}, {.25, .75, 0, 0}, {0, .75, .25, 0},
                                           {0, .25, .75, 0}, {0, 0, .75, .25}, {0, 0, .25, .75}, {0, 0, 0, .75}};
  const std::vector<double> want = separable(A, kRamp, A);
  EXPECT_DOUBLE_EQ(want[1 * 8 + 1], 1.25);
  EXPECT_DOUBLE_EQ(want[7 * 8 + 7], 8.4375);
  EXPECT_DOUBLE_EQ(want[7 * 8 + 0], 6.75);
  Tensor f2 = setup_filter({1, 3, 3, 1}, true, false, 1.0, std::nullopt, DType::f64);
  Tensor y = upsample2d(ramp(), f2);
  EXPECT_EQ(y.shape(), (Shape{1, 1, 8, 8}));
  expect_values(y, want);
  // The same through upfirdn2d directly, and with the separable 1-D filter.
  expect_values(upfirdn2d(ramp(), f2, 2, 1, {2, 1, 2, 1}, false, 4.0), want);
  Tensor f1 = setup_filter({1, 3, 3, 1}, true, false, 1.0, true, DType::f64);
  expect_values(upsample2d(ramp(), f1), want);
  // float32 input and filter.
  expect_values(upsample2d(ramp(DType::f32), setup_filter({1, 3, 3, 1})), want, 1e-5);
}

TEST(Resample, Upfirdn2dDownsampleValues) {
  // downsample2d with [1,3,3,1]/8 per axis (padding [1,1,1,1]): rows [3,3,1,0]/8 and [0,1,3,3]/8.
  const std::vector<std::vector<double>> B{{3.0 / 8, 3.0 / 8, 1.0 / 8, 0}, {0, 1.0 / 8, 3.0 / 8, 3.0 / 8}};
  const std::vector<double> want = separable(B, kRamp, B);
  expect_values(Tensor::from_vector<double>(want, {4}), {2.734375, 3.9375, 7.546875, 8.75});
  Tensor f2 = setup_filter({1, 3, 3, 1}, true, false, 1.0, std::nullopt, DType::f64);
  expect_values(downsample2d(ramp(), f2), want);
  expect_values(upfirdn2d(ramp(), f2, 1, 2, {1, 1, 1, 1}), want);
}

TEST(Resample, Upfirdn2dPaddingCropFlip) {
  // Negative padding crops: a 1x1 filter with padding -1 everywhere keeps the centre.
  Tensor one = Tensor::from_values({1}, {1}, DType::f64);
  expect_values(upfirdn2d(ramp(), one, 1, 1, {-1, -1, -1, -1}), {5, 6, 9, 10});
  // Mixed: x0 = -1 (crop column 0), x1 = +1 (a zero column), y0 = 0, y1 = -1 (crop the last row). The padded
  // plane is rows [1,2,3,0], [5,6,7,0], [9,10,11,0]; the 2x2 filter [[1,2],[3,4]] is applied flipped
  // ([[4,3],[2,1]]) unless flip_filter.
  Tensor f = Tensor::from_values({1, 2, 3, 4}, {2, 2}, DType::f64);
  expect_values(upfirdn2d(ramp(), f, 1, 1, {-1, 1, 0, -1}), {26, 36, 26, 66, 76, 50});
  expect_values(upfirdn2d(ramp(), f, 1, 1, {-1, 1, 0, -1}, true), {44, 54, 24, 84, 94, 40});
  // down = 2 keeps rows 0 and columns 0, 2; gain scales.
  expect_values(upfirdn2d(ramp(), f, 1, 2, {-1, 1, 0, -1}, false, 0.5), {13, 13});
  // Per-axis factors: up 2 along x only, with a 1x1 filter: zeros inserted between columns.
  Upfirdn2dParams p;
  p.upx = 2;
  Tensor row = Tensor::from_values({1, 2, 3, 4}, {1, 1, 2, 2}, DType::f64);
  expect_values(upfirdn2d(row, one, p), {1, 0, 2, 0, 3, 0, 4, 0});
}

TEST(Resample, Upfirdn2dGradientsAndAdjoint) {
  Tensor f4 = setup_filter({1, 3, 3, 1}, true, false, 1.0, std::nullopt, DType::f64);
  Tensor fa = Tensor::from_values({1, 2, 3, 4, 5, 6}, {2, 3}, DType::f64);  // asymmetric, rectangular
  Tensor f1 = Tensor::from_values({1, -2, 4}, {3}, DType::f64);           // separable, asymmetric
  struct Case {
    const char* what;
    Tensor f;
    Upfirdn2dParams p;
  };
  Upfirdn2dParams mixed = params(2, 1, {1, -1, 2, 0}, false, 1.5);
  mixed.upy = 1;
  mixed.downy = 2;
  const std::vector<Case> cases{
      {"up2 [1,3,3,1]", f4, params(2, 1, {2, 1, 2, 1}, false, 4)},
      {"down2 [1,3,3,1]", f4, params(1, 2, {1, 1, 1, 1})},
      {"up2 down2 asymmetric", fa, params(2, 2, {1, 2, 0, 3}, false, 2)},
      {"negative padding flip", fa, params(1, 1, {-1, 1, 1, -2}, true)},
      {"separable up3 down2", f1, params(3, 2, {2, 0, 1, 1})},
      {"per-axis", fa, mixed},
  };
  Tensor x = test::uniform64({1, 2, 4, 5}, 21);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    Tensor f = c.f;
    Upfirdn2dParams p = c.p;
    test::expect_gradients(c.what, [f, p](const Tensors& in) { return Tensors{upfirdn2d(in[0], f, p)}; }, {x});
    // <A x, y> = <x, A^T y> with A^T the StyleGAN2-ADA backward written out.
    Tensor xd = x.detach();
    Tensor ax = upfirdn2d(xd, f, p);
    Tensor y = test::uniform64(ax.shape(), 22, -1, 1, false);
    Tensor aty = upfirdn2d_adjoint(y, f, p, xd.shape());
    ASSERT_EQ(aty.shape(), xd.shape());
    EXPECT_NEAR(dot(ax, y), dot(xd, aty), 1e-12);
  }
  // Channels-last in: the same values, channels-last out, and gradients through it.
  Tensor xd = test::uniform64({2, 3, 4, 5}, 23, -1, 1, false);
  Tensor a = upsample2d(xd, f4), b = upsample2d(channels_last(xd), f4);
  EXPECT_TRUE(is_channels_last(b));
  expect_values(b, a.to_double_vector(), 1e-14);  // the compiler may fuse multiply-adds differently per layout
  // The general 2-D kernel too, with more channels than one channel block.
  Tensor xw = test::uniform64({2, 37, 4, 5}, 24, -1, 1, false);
  Tensor c = upfirdn2d(xw, fa, 2, 1, {1, 2, 0, 3}), d = upfirdn2d(channels_last(xw), fa, 2, 1, {1, 2, 0, 3});
  EXPECT_TRUE(is_channels_last(d));
  expect_values(d, c.to_double_vector(), 0);
  expect_values(downsample2d(channels_last(xw), f4), downsample2d(xw, f4).to_double_vector(), 1e-14);
  test::expect_gradients("upfirdn2d channels-last",
                         [f4](const Tensors& in) { return Tensors{downsample2d(channels_last(in[0]), f4)}; }, {x});
}

TEST(Resample, Upfirdn2dMatchesLiteralReference) {
  Generator gen(77, 3);
  auto pick = [&](int64_t lo, int64_t hi) { return lo + static_cast<int64_t>(gen.uniform() * (hi - lo + 1)) % (hi - lo + 1); };
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 60; ++trial) {
    const int64_t H = pick(1, 5), W = pick(1, 5);
    const bool sep = gen.uniform() < 0.4;
    const int64_t fh = pick(1, 4), fw = sep ? fh : pick(1, 4);
    Upfirdn2dParams p;
    p.upx = pick(1, 3);
    p.upy = pick(1, 3);
    p.downx = pick(1, 3);
    p.downy = pick(1, 3);
    p.padx0 = pick(-2, 3);
    p.padx1 = pick(-2, 3);
    p.pady0 = pick(-2, 3);
    p.pady1 = pick(-2, 3);
    p.flip_filter = gen.uniform() < 0.5;
    p.gain = 0.5 + gen.uniform();
    if (H * p.upy + p.pady0 + p.pady1 < fh || W * p.upx + p.padx0 + p.padx1 < fw) continue;
    Tensor x = test::uniform64({1, 1, H, W}, 100 + trial, -1, 1, false);
    Tensor f = test::uniform64(sep ? Shape{fh} : Shape{fh, fw}, 200 + trial, -1, 1, false);
    std::vector<double> f2 = f.to_double_vector();
    if (sep) {
      f2.clear();
      for (double a : f.to_double_vector())
        for (double b : f.to_double_vector()) f2.push_back(a * b);
    }
    int64_t Ho = 0, Wo = 0;
    const std::vector<double> want = upfirdn2d_literal(x.to_double_vector(), H, W, f2, fh, fw, p, Ho, Wo);
    Tensor y = upfirdn2d(x, f, p);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << " x " << H << "x" << W << " f " << fh << "x" << fw
                                      << " up " << p.upx << "," << p.upy << " down " << p.downx << "," << p.downy
                                      << " pad " << p.padx0 << "," << p.padx1 << "," << p.pady0 << "," << p.pady1);
    ASSERT_EQ(y.shape(), (Shape{1, 1, Ho, Wo}));
    expect_values(y, want);
    // And its gradient is the adjoint.
    Tensor yy = test::uniform64(y.shape(), 300 + trial, -1, 1, false);
    EXPECT_NEAR(dot(y, yy), dot(x, upfirdn2d_adjoint(yy, f, p, x.shape())), 1e-12);
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

// --- nearest -------------------------------------------------------------------------------------------

TEST(Resample, NearestValues) {
  // 4 -> 3: src = floor(dst * 4/3) = 0, 1, 2; 4 -> 6: floor(dst * 2/3) = 0, 0, 1, 2, 2, 3.
  std::vector<double> want;
  for (int r : {0, 1, 2})
    for (int c : {0, 0, 1, 2, 2, 3}) want.push_back(4 * r + c);
  expect_values(resize_nearest(ramp(), 3, 6), want);
  // 2x: each pixel repeated.
  Tensor x = Tensor::from_values({1, 2, 3, 4}, {1, 1, 2, 2}, DType::f64);
  expect_values(resize_nearest(x, 4, 4), {1, 1, 2, 2, 1, 1, 2, 2, 3, 3, 4, 4, 3, 3, 4, 4});
  // 4 -> 2 keeps even indices; 4 -> 1 the first.
  expect_values(resize_nearest(ramp(), 2, 1), {0, 8});
  expect_values(resize_nearest(ramp(DType::f32), 3, 6), want, 0);
}

TEST(Resample, NearestGradientsAndAdjoint) {
  Tensor x = test::uniform64({2, 2, 3, 4}, 31);
  for (auto [h, w] : {std::pair<int64_t, int64_t>{5, 7}, {2, 3}, {6, 8}, {3, 4}}) {
    test::expect_gradients("resize_nearest",
                           [h, w](const Tensors& in) { return Tensors{resize_nearest(in[0], h, w)}; }, {x});
    Tensor xd = x.detach();
    Tensor ax = resize_nearest(xd, h, w);
    Tensor y = test::uniform64(ax.shape(), 32, -1, 1, false);
    EXPECT_NEAR(dot(ax, y), dot(xd, resize_nearest_backward(y, xd.shape())), 1e-12);
  }
  Tensor g = test::uniform64({2, 2, 5, 3}, 33);
  test::expect_gradients("resize_nearest_backward",
                         [](const Tensors& in) { return Tensors{resize_nearest_backward(in[0], {2, 2, 3, 4})}; }, {g});
  test::expect_gradients("resize_nearest channels-last",
                         [](const Tensors& in) { return Tensors{resize_nearest(channels_last(in[0]), 5, 3)}; }, {x});
  Tensor xw = test::uniform64({2, 37, 3, 4}, 34, -1, 1, false);  // more channels than one channel block
  Tensor a = resize_nearest(xw, 5, 7), b = resize_nearest(channels_last(xw), 5, 7);
  EXPECT_TRUE(is_channels_last(b));
  expect_values(b, a.to_double_vector(), 0);
  Tensor gw = test::uniform64({2, 37, 5, 7}, 35, -1, 1, false);
  Tensor gb = resize_nearest_backward(channels_last(gw), xw.shape());
  EXPECT_TRUE(is_channels_last(gb));
  expect_values(gb, resize_nearest_backward(gw, xw.shape()).to_double_vector(), 0);
}

// --- bilinear ------------------------------------------------------------------------------------------

TEST(Resample, BilinearValues) {
  // 4 -> 2: src = 2 dst + 0.5 = 0.5, 2.5; the ramp is linear so the result is 4 src_h + src_w.
  expect_values(resize_bilinear(ramp(), 2, 2), {2.5, 4.5, 10.5, 12.5});
  // 4 -> 3: src = (dst + 0.5) * 4/3 - 0.5 = 1/6, 1.5, 17/6.
  std::vector<double> s3{1.0 / 6, 1.5, 17.0 / 6}, want;
  for (double r : s3)
    for (double c : s3) want.push_back(4 * r + c);
  expect_values(resize_bilinear(ramp(), 3, 3), want);
  // 2 -> 4 upscaling with torch's edges: src = -0.25 (clamped to 0), 0.25, 0.75, 1.25 (the last pixel repeats),
  // i.e. weights (1, 0), (.75, .25), (.25, .75), (0, 1) along each axis.
  Tensor x = Tensor::from_values({1, 2, 3, 5}, {1, 1, 2, 2}, DType::f64);
  expect_values(resize_bilinear(x, 4, 4), {1, 1.25, 1.75, 2, 1.5, 1.8125, 2.4375, 2.75, 2.5, 2.9375, 3.8125, 4.25, 3,
                                           3.5, 4.5, 5});
  // Mixed: 3 -> 5 along h (src 0 (clamped), .4, 1, 1.6, 2 (edge)), 5 -> 2 along w (src .75, 3.25) on
  // x[h][w] = 5h + w^2: y = 5 src_h + (w^2 interpolated: .75 and 10.75).
  std::vector<double> v;
  for (int h = 0; h < 3; ++h)
    for (int w = 0; w < 5; ++w) v.push_back(5 * h + w * w);
  Tensor m = Tensor::from_vector<double>(v, {1, 1, 3, 5});
  expect_values(resize_bilinear(m, 5, 2), {0.75, 10.75, 2.75, 12.75, 5.75, 15.75, 8.75, 18.75, 10.75, 20.75});
  // Same size: a copy; float32.
  expect_values(resize_bilinear(ramp(), 4, 4), ramp().to_double_vector());
  expect_values(resize_bilinear(ramp(DType::f32), 2, 2), {2.5, 4.5, 10.5, 12.5}, 1e-6);
}

TEST(Resample, BilinearGradientsAndAdjoint) {
  Tensor x = test::uniform64({2, 2, 3, 4}, 41);
  for (auto [h, w] : {std::pair<int64_t, int64_t>{5, 7}, {2, 3}, {6, 8}, {1, 1}}) {
    test::expect_gradients("resize_bilinear",
                           [h, w](const Tensors& in) { return Tensors{resize_bilinear(in[0], h, w)}; }, {x});
    Tensor xd = x.detach();
    Tensor ax = resize_bilinear(xd, h, w);
    Tensor y = test::uniform64(ax.shape(), 42, -1, 1, false);
    EXPECT_NEAR(dot(ax, y), dot(xd, resize_bilinear_backward(y, xd.shape())), 1e-12);
  }
  Tensor g = test::uniform64({2, 2, 5, 3}, 43);
  test::expect_gradients("resize_bilinear_backward",
                         [](const Tensors& in) { return Tensors{resize_bilinear_backward(in[0], {2, 2, 3, 4})}; },
                         {g});
  test::expect_gradients("resize_bilinear channels-last",
                         [](const Tensors& in) { return Tensors{resize_bilinear(channels_last(in[0]), 5, 3)}; }, {x});
  Tensor xw = test::uniform64({2, 37, 3, 4}, 45, -1, 1, false);  // more channels than one channel block
  Tensor a = resize_bilinear(xw, 5, 7), b = resize_bilinear(channels_last(xw), 5, 7);
  EXPECT_TRUE(is_channels_last(b));
  expect_values(b, a.to_double_vector(), 1e-14);  // the compiler may fuse multiply-adds differently per layout
  Tensor gy = test::uniform64({2, 37, 5, 7}, 44, -1, 1, false);
  Tensor gb = resize_bilinear_backward(channels_last(gy), xw.shape());
  EXPECT_TRUE(is_channels_last(gb));
  expect_values(gb, resize_bilinear_backward(gy, xw.shape()).to_double_vector(), 1e-14);
}

// --- pixel shuffle -------------------------------------------------------------------------------------

TEST(Resample, PixelShuffle) {
  // out[c][h*r + i][w*r + j] = x[c*r*r + i*r + j][h][w].
  Tensor x = reshape(Tensor::arange(8, DType::f64), {1, 4, 1, 2});
  Tensor y = pixel_shuffle(x, 2);
  EXPECT_EQ(y.shape(), (Shape{1, 1, 2, 4}));
  expect_values(y, {0, 2, 1, 3, 4, 6, 5, 7});
  expect_values(pixel_unshuffle(y, 2), x.to_double_vector());
  EXPECT_EQ(pixel_unshuffle(y, 2).shape(), x.shape());
  // Channels-last and 3-D inputs.
  Tensor z = test::uniform64({2, 8, 3, 2}, 51, -1, 1, false);
  expect_values(pixel_shuffle(channels_last(z), 2), pixel_shuffle(z, 2).to_double_vector(), 0);
  EXPECT_EQ(pixel_shuffle(Tensor::zeros({9, 2, 2}, DType::f64), 3).shape(), (Shape{1, 6, 6}));
  Tensor w = test::uniform64({1, 8, 2, 3}, 52);
  test::expect_gradients("pixel_shuffle", [](const Tensors& in) { return Tensors{pixel_shuffle(in[0], 2)}; }, {w});
  Tensor u = test::uniform64({1, 2, 4, 2}, 53);
  test::expect_gradients("pixel_unshuffle", [](const Tensors& in) { return Tensors{pixel_unshuffle(in[0], 2)}; },
                         {u});
}

TEST(Resample, Errors) {
  Tensor x = ramp();
  Tensor f = setup_filter({1, 3, 3, 1}, true, false, 1.0, std::nullopt, DType::f64);
  expect_error([&] { upfirdn2d(x, f, 1, 1, {-1, -1, 0, 0}); }, "upfirdn2d: input float64[1,1,4,4]");
  expect_error([&] { upfirdn2d(x, f, 0, 1); }, "upfirdn2d: up and down factors must be >= 1");
  expect_error([&] { upfirdn2d(x, Tensor::ones({1, 2, 2}, DType::f64)); }, "upfirdn2d: the filter must be");
  Tensor fg = f.detach();
  fg.set_requires_grad(true);
  expect_error([&] { upfirdn2d(x, fg); }, "upfirdn2d: the filter is a constant");
  expect_error([&] { upfirdn2d(Tensor::zeros({4, 4}, DType::f64), f); }, "upfirdn2d: expected a 4-D NCHW input");
  expect_error([&] { setup_filter({}); }, "setup_filter: no filter taps");
  expect_error([&] { setup_filter({1, -1}); }, "setup_filter: cannot normalise");
  expect_error([&] { resize_nearest(x, 0, 2); }, "resize_nearest: output size must be positive, got 0x2");
  expect_error([&] { resize_bilinear(Tensor::zeros({1, 4, 4}, DType::f64), 2, 2); },
               "resize_bilinear: expected a 4-D NCHW input, got float64[1,4,4]");
  expect_error([&] { resize_bilinear_backward(Tensor::zeros({1, 1, 2, 2}, DType::f64), {1, 2, 4, 4}); },
               "resize_bilinear_backward: input shape [1,2,4,4]");
  expect_error([&] { resize_nearest_backward(Tensor::zeros({1, 1, 2, 2}, DType::i64), {1, 1, 4, 4}); },
               "resize_nearest_backward: expected a floating-point gradient");
  expect_error([&] { pixel_shuffle(Tensor::zeros({1, 6, 2, 2}), 2); },
               "pixel_shuffle: channels of float32[1,6,2,2] are not divisible by r^2 = 4");
  expect_error([&] { pixel_shuffle(Tensor::zeros({2, 2}), 2); }, "pixel_shuffle: expected at least 3 dims");
  expect_error([&] { pixel_unshuffle(Tensor::zeros({1, 1, 3, 4}), 2); },
               "pixel_unshuffle: height and width of float32[1,1,3,4] are not divisible by the factor 2");
  expect_error([&] { pixel_unshuffle(x, 0); }, "pixel_unshuffle: downscale factor must be positive");
}

TEST(Resample, SameResultForAnyThreadCount) {
  Tensor x = test::uniform64({2, 8, 32, 32}, 61, -1, 1, false);
  Tensor g = test::uniform64({2, 8, 48, 48}, 62, -1, 1, false);
  Tensor f4 = setup_filter({1, 3, 3, 1}, true, false, 1.0, std::nullopt, DType::f64);
  Tensor fa = Tensor::from_values({1, 2, 3, 4, 5, 6}, {2, 3}, DType::f64);
  auto run = [&] {
    return std::vector<std::vector<double>>{upsample2d(x, f4).to_double_vector(),
                                            upfirdn2d(x, fa, 2, 1, {1, 1, 1, 1}).to_double_vector(),
                                            resize_bilinear_backward(g, x.shape()).to_double_vector(),
                                            resize_nearest_backward(g, x.shape()).to_double_vector()};
  };
  test::expect_same_for_1_and_4_threads(run);
}

}  // namespace hf
