#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "framework/core/threads.h"
#include "framework/ops/conv.h"
#include "framework/ops/ops.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;
using test::expect_gradients;
using test::expect_values;

Conv2dGeometry geo(int64_t sh, int64_t sw, int64_t ph, int64_t pw, int64_t dh, int64_t dw, int64_t groups) {
  return Conv2dGeometry{sh, sw, ph, pw, dh, dw, groups};
}

// The direct convolution: calls tap(x index, w index, y index) for every multiply-add of
// y[n, o, oy, ox] += x[n, c, iy, ix] * w[o, c - group offset, i, j] (row-major flat indices).
template <typename Tap>
Shape direct_conv(const Shape& xs, const Shape& ws, const Conv2dGeometry& g, Tap tap) {
  const int64_t N = xs[0], C = xs[1], H = xs[2], W = xs[3], O = ws[0], cg = ws[1], kh = ws[2], kw = ws[3];
  const int64_t og = O / g.groups;
  const int64_t Ho = (H + 2 * g.pad_h - g.dilation_h * (kh - 1) - 1) / g.stride_h + 1;
  const int64_t Wo = (W + 2 * g.pad_w - g.dilation_w * (kw - 1) - 1) / g.stride_w + 1;
  for (int64_t n = 0; n < N; ++n)
    for (int64_t o = 0; o < O; ++o)
      for (int64_t oy = 0; oy < Ho; ++oy)
        for (int64_t ox = 0; ox < Wo; ++ox)
          for (int64_t c = 0; c < cg; ++c)
            for (int64_t i = 0; i < kh; ++i)
              for (int64_t j = 0; j < kw; ++j) {
                const int64_t iy = oy * g.stride_h - g.pad_h + i * g.dilation_h;
                const int64_t ix = ox * g.stride_w - g.pad_w + j * g.dilation_w;
                if (iy < 0 || iy >= H || ix < 0 || ix >= W) continue;
                const int64_t ci = (o / og) * cg + c;
                tap(((n * C + ci) * H + iy) * W + ix, ((o * cg + c) * kh + i) * kw + j, ((n * O + o) * Ho + oy) * Wo + ox);
              }
  return {N, O, Ho, Wo};
}

std::vector<double> direct_forward(const Tensor& x, const Tensor& w, const Conv2dGeometry& g) {
  const std::vector<double> xv = x.to_double_vector(), wv = w.to_double_vector();
  std::vector<double> y;
  Shape ys = direct_conv(x.shape(), w.shape(), g, [](int64_t, int64_t, int64_t) {});
  y.assign(shape_numel(ys), 0.0);
  direct_conv(x.shape(), w.shape(), g, [&](int64_t xi, int64_t wi, int64_t yi) { y[yi] += xv[xi] * wv[wi]; });
  return y;
}

std::vector<double> direct_input_grad(const Tensor& gy, const Tensor& w, const Shape& xs, const Conv2dGeometry& g) {
  const std::vector<double> gv = gy.to_double_vector(), wv = w.to_double_vector();
  std::vector<double> gx(shape_numel(xs), 0.0);
  direct_conv(xs, w.shape(), g, [&](int64_t xi, int64_t wi, int64_t yi) { gx[xi] += gv[yi] * wv[wi]; });
  return gx;
}

std::vector<double> direct_weight_grad(const Tensor& x, const Tensor& gy, const Shape& ws, const Conv2dGeometry& g) {
  const std::vector<double> xv = x.to_double_vector(), gv = gy.to_double_vector();
  std::vector<double> gw(shape_numel(ws), 0.0);
  direct_conv(x.shape(), ws, g, [&](int64_t xi, int64_t wi, int64_t yi) { gw[wi] += xv[xi] * gv[yi]; });
  return gw;
}

// The transposed convolution as a scatter: every input element adds x * w[ci, o] at its strided place.
std::vector<double> scatter_transpose(const Tensor& x, const Tensor& w, const Shape& ys, const Conv2dGeometry& g) {
  const std::vector<double> xv = x.to_double_vector(), wv = w.to_double_vector();
  const int64_t N = x.size(0), C = x.size(1), H = x.size(2), W = x.size(3);
  const int64_t og = w.size(1), kh = w.size(2), kw = w.size(3), cg = C / g.groups;
  const int64_t O = ys[1], Ho = ys[2], Wo = ys[3];
  std::vector<double> y(shape_numel(ys), 0.0);
  for (int64_t n = 0; n < N; ++n)
    for (int64_t ci = 0; ci < C; ++ci)
      for (int64_t iy = 0; iy < H; ++iy)
        for (int64_t ix = 0; ix < W; ++ix)
          for (int64_t o = 0; o < og; ++o)
            for (int64_t i = 0; i < kh; ++i)
              for (int64_t j = 0; j < kw; ++j) {
                const int64_t oy = iy * g.stride_h - g.pad_h + i * g.dilation_h;
                const int64_t ox = ix * g.stride_w - g.pad_w + j * g.dilation_w;
                if (oy < 0 || oy >= Ho || ox < 0 || ox >= Wo) continue;
                const int64_t oc = (ci / cg) * og + o;
                y[((n * O + oc) * Ho + oy) * Wo + ox] +=
                    xv[((n * C + ci) * H + iy) * W + ix] * wv[((ci * og + o) * kh + i) * kw + j];
              }
  return y;
}

struct ConvCase {
  const char* name;
  Shape x, w;
  Conv2dGeometry g;
};

std::vector<ConvCase> conv_cases() {
  return {
      {"plain 3x3", {2, 3, 5, 5}, {4, 3, 3, 3}, {}},
      {"stride 2, padding 1", {2, 3, 7, 6}, {4, 3, 3, 3}, conv_geometry(2, 1)},
      {"dilation 2, padding 2", {1, 2, 9, 8}, {3, 2, 3, 3}, conv_geometry(1, 2, 2)},
      {"groups 2", {2, 4, 6, 6}, {6, 2, 3, 3}, conv_geometry(1, 1, 1, 2)},
      {"depthwise x2", {2, 3, 6, 5}, {6, 1, 3, 3}, conv_geometry(1, 1, 1, 3)},
      {"1x1", {2, 3, 4, 4}, {5, 3, 1, 1}, {}},
      {"non-square 2x3, per-axis geometry", {2, 2, 7, 9}, {3, 2, 2, 3}, geo(2, 1, 1, 0, 1, 2, 1)},
      // Several pixel blocks and input-channel blocks per group in the reference kernels.
      {"blocks: 289 pixels, 18 channels per group", {2, 36, 17, 17}, {8, 18, 3, 3}, conv_geometry(1, 1, 1, 2)},
  };
}

TEST(Conv2d, ForwardAndKernelsMatchDirectConvolution) {
  uint64_t seed = 1;
  for (const ConvCase& k : conv_cases()) {
    SCOPED_TRACE(k.name);
    Tensor x = test::uniform64(k.x, ++seed, -1, 1, false), w = test::uniform64(k.w, ++seed, -1, 1, false);
    std::vector<double> want = direct_forward(x, w, k.g);
    Tensor y = conv2d(x, w, Tensor(), k.g);
    expect_values(y, want, 1e-12);
    // float32 against the float64 direct result.
    Tensor y32 = conv2d(to_dtype(x, DType::f32), to_dtype(w, DType::f32), Tensor(), k.g);
    EXPECT_EQ(y32.dtype(), DType::f32);
    expect_values(y32, want, 1e-4);
    // The two gradient kernels against the direct adjoints.
    Tensor gy = test::uniform64(y.shape(), ++seed, -1, 1, false);
    expect_values(conv2d_input_grad(gy, w, k.x, k.g), direct_input_grad(gy, w, k.x, k.g), 1e-12);
    expect_values(conv2d_weight_grad(x, gy, k.w, k.g), direct_weight_grad(x, gy, k.w, k.g), 1e-12);
  }
}

TEST(Conv2d, HandComputedValues) {
  // 1x1x3x3 input 1..9, 2x2 kernel of ones, padding 0: sums of each 2x2 window.
  Tensor x = Tensor::from_values({1, 2, 3, 4, 5, 6, 7, 8, 9}, {1, 1, 3, 3}, DType::f64);
  Tensor w = Tensor::ones({1, 1, 2, 2}, DType::f64);
  Tensor b = Tensor::from_values({0.5}, {1}, DType::f64);
  EXPECT_EQ(conv2d(x, w, b).to_vector<double>(), (std::vector<double>{12.5, 16.5, 24.5, 28.5}));
  // Stride 2, padding 1: windows at the corners see one, two or four values.
  EXPECT_EQ(conv2d(x, w, Tensor(), conv_geometry(2, 1)).to_vector<double>(), (std::vector<double>{1, 5, 11, 28}));
}

TEST(Conv2d, BiasBroadcastsOverChannels) {
  Tensor x = test::uniform64({2, 3, 5, 4}, 3, -1, 1, false), w = test::uniform64({4, 3, 3, 3}, 4, -1, 1, false);
  Tensor b = Tensor::from_values({1, -2, 3, 0.5}, {4}, DType::f64);
  std::vector<double> want = direct_forward(x, w, conv_geometry(1, 1));
  const int64_t plane = 5 * 4;
  for (size_t i = 0; i < want.size(); ++i) want[i] += b.to_vector<double>()[(i / plane) % 4];
  expect_values(conv2d(x, w, b, conv_geometry(1, 1)), want, 1e-12);
}

TEST(Conv2d, StridedInputsAreReadThroughTheirStrides) {
  // A channels-last input (NHWC memory, NCHW logical) and a non-contiguous output gradient.
  Tensor nhwc = test::uniform64({2, 5, 6, 3}, 5, -1, 1, false);
  Tensor x = permute(nhwc, {0, 3, 1, 2});
  ASSERT_FALSE(x.is_contiguous());
  Tensor w = test::uniform64({4, 3, 3, 3}, 6, -1, 1, false);
  const Conv2dGeometry g = conv_geometry(2, 1);
  expect_values(conv2d(x, w, Tensor(), g), direct_forward(x, w, g), 1e-12);
  Tensor gy = permute(test::uniform64({2, 3, 3, 4}, 7, -1, 1, false), {0, 3, 1, 2});  // [2, 4, 3, 3]
  ASSERT_FALSE(gy.is_contiguous());
  expect_values(conv2d_weight_grad(x, gy, w.shape(), g), direct_weight_grad(x, gy, w.shape(), g), 1e-12);
  Tensor wt = permute(test::uniform64({3, 3, 4, 3}, 8, -1, 1, false), {2, 3, 0, 1});  // [4, 3, 3, 3], strided
  expect_values(conv2d_input_grad(gy, wt, x.shape(), g), direct_input_grad(gy, wt, x.shape(), g), 1e-12);
  // Gradients reach a channels-last leaf.
  Tensor xl = permute(test::uniform64({2, 5, 5, 2}, 9), {0, 3, 1, 2});
  expect_gradients("conv2d of channels-last x", [&](const Tensors& in) {
    return Tensors{conv2d(in[0], in[1], Tensor(), conv_geometry(1, 1))};
  }, {xl, test::uniform64({2, 2, 3, 3}, 10)});
}

TEST(Conv2d, EmptyBatch) {
  Tensor x = Tensor::zeros({0, 3, 5, 5}, DType::f64).set_requires_grad(true);
  Tensor w = test::uniform64({4, 3, 3, 3}, 1);
  Tensor y = conv2d(x, w, Tensor(), conv_geometry(2, 1));
  EXPECT_EQ(y.shape(), Shape({0, 4, 3, 3}));
  Tensors g = grad({sum(y)}, {x, w});
  EXPECT_EQ(g[0].shape(), x.shape());
  EXPECT_EQ(g[1].to_vector<double>(), std::vector<double>(w.numel(), 0.0));
}

TEST(Conv2d, ResultsDoNotDependOnTheThreadCount) {
  Generator gen(3);
  Tensor x = Tensor::randn({3, 20, 18, 18}, gen), w = Tensor::randn({8, 10, 3, 3}, gen);
  const Conv2dGeometry g = conv_geometry(1, 1, 1, 2);
  Tensor gy = Tensor::randn({3, 8, 18, 18}, gen);
  const int before = num_threads();
  auto run = [&](int threads) {
    set_num_threads(threads);
    return std::vector<std::vector<float>>{conv2d(x, w, Tensor(), g).to_vector<float>(),
                                           conv2d_input_grad(gy, w, x.shape(), g).to_vector<float>(),
                                           conv2d_weight_grad(x, gy, w.shape(), g).to_vector<float>()};
  };
  auto one = run(1), three = run(3);
  set_num_threads(before);
  EXPECT_EQ(one, three);
}

TEST(ConvTranspose2d, MatchesScatter) {
  struct Case {
    const char* name;
    Shape x, w;
    Conv2dGeometry g;
    int64_t oph, opw;
  };
  const std::vector<Case> cases = {
      {"stride 2, padding 1, output_padding 1", {2, 3, 4, 5}, {3, 2, 3, 3}, conv_geometry(2, 1), 1, 1},
      {"groups 2", {2, 4, 3, 3}, {4, 3, 3, 3}, conv_geometry(2, 0, 1, 2), 0, 1},
      {"dilation 2", {1, 2, 4, 4}, {2, 3, 3, 3}, conv_geometry(1, 1, 2), 0, 0},
      {"per-axis", {2, 2, 3, 4}, {2, 2, 2, 3}, geo(2, 3, 1, 0, 1, 1, 1), 1, 2},
  };
  uint64_t seed = 20;
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    Tensor x = test::uniform64(k.x, ++seed, -1, 1, false), w = test::uniform64(k.w, ++seed, -1, 1, false);
    const int64_t O = k.w[1] * k.g.groups;
    Tensor b = test::uniform64({O}, ++seed, -1, 1, false);
    Tensor y = conv_transpose2d(x, w, b, k.g, k.oph, k.opw);
    const int64_t ho = (k.x[2] - 1) * k.g.stride_h - 2 * k.g.pad_h + k.g.dilation_h * (k.w[2] - 1) + k.oph + 1;
    const int64_t wo = (k.x[3] - 1) * k.g.stride_w - 2 * k.g.pad_w + k.g.dilation_w * (k.w[3] - 1) + k.opw + 1;
    ASSERT_EQ(y.shape(), Shape({k.x[0], O, ho, wo})) << k.name;
    std::vector<double> want = scatter_transpose(x, w, y.shape(), k.g);
    const std::vector<double> bv = b.to_vector<double>();
    for (size_t i = 0; i < want.size(); ++i) want[i] += bv[(i / (ho * wo)) % O];
    expect_values(y, want, 1e-12);
  }
  // The square-geometry overload, torch's argument order.
  Tensor x = test::uniform64({1, 2, 3, 3}, 40, -1, 1, false), w = test::uniform64({2, 1, 3, 3}, 41, -1, 1, false);
  Tensor y = conv_transpose2d(x, w, Tensor(), 2, 1, 1, 2, 1);
  ASSERT_EQ(y.shape(), Shape({1, 2, 6, 6}));
  expect_values(y, scatter_transpose(x, w, y.shape(), conv_geometry(2, 1, 1, 2)), 1e-12);
}

TEST(Conv2d, Gradients) {
  const std::vector<std::pair<const char*, Conv2dGeometry>> geos = {
      {"plain", {}}, {"stride 2, padding 1", conv_geometry(2, 1)}, {"dilation 2, padding 1", conv_geometry(1, 1, 2)}};
  uint64_t seed = 50;
  for (const auto& [name, g] : geos) {
    Conv2dGeometry gg = g;
    expect_gradients(std::string("conv2d ") + name, [gg](const Tensors& in) {
      return Tensors{conv2d(in[0], in[1], in[2], gg)};
    }, {test::uniform64({2, 3, 5, 5}, ++seed), test::uniform64({2, 3, 3, 3}, ++seed), test::uniform64({2}, ++seed)});
  }
  expect_gradients("conv2d groups 2", [](const Tensors& in) {
    return Tensors{conv2d(in[0], in[1], in[2], conv_geometry(1, 1, 1, 2))};
  }, {test::uniform64({2, 2, 5, 5}, 60), test::uniform64({2, 1, 3, 3}, 61), test::uniform64({2}, 62)});
  expect_gradients("conv2d non-square", [](const Tensors& in) {
    return Tensors{conv2d(in[0], in[1], Tensor(), geo(2, 1, 1, 0, 1, 2, 1))};
  }, {test::uniform64({2, 2, 5, 6}, 63), test::uniform64({2, 2, 2, 3}, 64)});
}

TEST(Conv2d, ActivationFusedAtInferenceEqualsTheComposition) {
  // With a graph: the composition itself, so its gradients are those of conv2d, leaky_relu and prelu.
  expect_gradients("conv2d + leaky_relu", [](const Tensors& in) {
    return Tensors{conv2d(in[0], in[1], in[2], conv_geometry(1, 1), ConvActivation::leaky_relu(0.2))};
  }, {test::uniform64({2, 3, 5, 5}, 70), test::uniform64({4, 3, 3, 3}, 71), test::uniform64({4}, 72)});
  expect_gradients("conv2d + prelu", [](const Tensors& in) {
    return Tensors{conv2d(in[0], in[1], in[2], conv_geometry(1, 1), ConvActivation::prelu(in[3]))};
  }, {test::uniform64({2, 3, 5, 5}, 76), test::uniform64({4, 3, 3, 3}, 77), test::uniform64({4}, 78),
      test::uniform64({4}, 79, 0.1, 0.5)});
  // Without: one fused kernel (oneDNN's post-ops for float32), the same values as the composition.
  for (int64_t cin : {3, 16}) {  // 3: the few-channel path
    const Tensor x = to_dtype(test::uniform64({2, cin, 6, 7}, 73, -1, 1, false), DType::f32);
    const Tensor w = to_dtype(test::uniform64({8, cin, 3, 3}, 74, -1, 1, false), DType::f32);
    const Tensor b = to_dtype(test::uniform64({8}, 75, -1, 1, false), DType::f32);
    const Tensor slopes = to_dtype(test::uniform64({8}, 80, 0.1, 0.5, false), DType::f32);
    const Tensor one = Tensor::full({1}, 0.3, DType::f32);
    const Conv2dGeometry g = conv_geometry(1, 1);
    const Tensor with_bias = conv2d(x, w, b, g);
    const Tensor leaky = leaky_relu(with_bias, 0.2), relu0 = leaky_relu(with_bias, 0.0),
                 pre = prelu(with_bias, slopes), pre1 = prelu(with_bias, one);
    NoGradGuard ng;
    expect_values(conv2d(x, w, b, g, ConvActivation::leaky_relu(0.2)), leaky.to_double_vector(), 1e-5);
    expect_values(conv2d(x, w, b, g, ConvActivation::leaky_relu(0.0)), relu0.to_double_vector(), 1e-5);
    expect_values(conv2d(x, w, b, g, ConvActivation::prelu(slopes)), pre.to_double_vector(), 1e-5);
    expect_values(conv2d(x, w, b, g, ConvActivation::prelu(one)), pre1.to_double_vector(), 1e-5);
    expect_values(conv2d(x, w, b, g), with_bias.to_double_vector(), 1e-5);
    expect_error([&] { conv2d(x, w, Tensor::zeros({7}), g, ConvActivation::leaky_relu(0.2)); }, "bias must be [8]");
    expect_error([&] { conv2d(x, w, b, g, ConvActivation::prelu(Tensor::zeros({3}))); }, "prelu slopes");
  }
}

TEST(ConvTranspose2d, Gradients) {
  expect_gradients("conv_transpose2d", [](const Tensors& in) {
    return Tensors{conv_transpose2d(in[0], in[1], in[2], 2, 1, 1)};
  }, {test::uniform64({2, 3, 3, 3}, 70), test::uniform64({3, 2, 3, 3}, 71), test::uniform64({2}, 72)});
  expect_gradients("conv_transpose2d groups 2, dilation 2", [](const Tensors& in) {
    return Tensors{conv_transpose2d(in[0], in[1], Tensor(), 1, 1, 0, 2, 2)};
  }, {test::uniform64({2, 2, 3, 3}, 73), test::uniform64({2, 1, 3, 3}, 74)});
}

TEST(Conv2d, PrimitiveGradients) {
  const Conv2dGeometry g = conv_geometry(2, 1);
  const Shape xs{2, 3, 5, 5}, ws{2, 3, 3, 3};  // output [2, 2, 3, 3]
  expect_gradients("conv2d_input_grad", [&](const Tensors& in) {
    return Tensors{conv2d_input_grad(in[0], in[1], xs, g)};
  }, {test::uniform64({2, 2, 3, 3}, 80), test::uniform64(ws, 81)});
  expect_gradients("conv2d_weight_grad", [&](const Tensors& in) {
    return Tensors{conv2d_weight_grad(in[0], in[1], ws, g)};
  }, {test::uniform64(xs, 82), test::uniform64({2, 2, 3, 3}, 83)});
  expect_gradients("conv2d_nobias groups 2", [](const Tensors& in) {
    return Tensors{conv2d_nobias(in[0], in[1], conv_geometry(1, 0, 1, 2))};
  }, {test::uniform64({2, 2, 4, 4}, 84), test::uniform64({2, 1, 3, 3}, 85)});
}

// R1 penalty of a small conv discriminator: D(x) = mean(conv(avgpool2x2(leaky_relu(conv(x))))), R1 = |dD/dx|^2.
// Its gradient with respect to D's weights goes through the double backward of every conv primitive (the biases
// only move the leaky_relu kinks, so R1 does not depend on them).
TEST(Conv2d, R1PenaltyGradientMatchesFiniteDifferences) {
  Tensor x = test::uniform64({2, 2, 6, 6}, 90);
  const int64_t C = 3;
  Tensor pool = Tensor::full({C, 1, 2, 2}, 0.25, DType::f64);  // 2x2 average pooling as a depthwise conv
  Tensor b1 = test::uniform64({C}, 91, -0.5, 0.5, false), b2 = test::uniform64({2}, 92, -0.5, 0.5, false);
  auto r1 = [x, pool, b1, b2](const Tensors& w) {
    Tensor h = leaky_relu(conv2d(x, w[0], b1, conv_geometry(1, 1)), 0.2);
    Tensor d = mean(conv2d(conv2d(h, pool, Tensor(), conv_geometry(2, 0, 1, C)), w[1], b2));
    Tensor gx = grad({d}, {x}, {}, /*create_graph=*/true)[0];
    return Tensors{sum(gx * gx)};
  };
  Tensors weights{test::uniform64({C, 2, 3, 3}, 93), test::uniform64({2, C, 2, 2}, 94)};
  expect_gradients("R1 penalty", r1, weights);  // its second derivative too: third order through the convs
  // backward() into .grad gives the same gradient as grad().
  Tensors g = grad(r1(weights), weights);
  r1(weights)[0].backward();
  for (size_t i = 0; i < 2; ++i)
    expect_values(weights[i].grad(), g[i].to_double_vector(), 1e-12);
  EXPECT_GT(std::abs(g[0].to_double_vector()[0]), 0.0);
}

TEST(Conv2d, Errors) {
  Tensor x = test::uniform64({1, 3, 5, 5}, 1, -1, 1, false), w = test::uniform64({4, 3, 3, 3}, 2, -1, 1, false);
  expect_error([&] { conv2d(test::uniform64({3, 5, 5}, 1), w); }, {"conv2d", "4-D", "float64[3,5,5]"});
  expect_error([&] { conv2d(x, test::uniform64({4, 3, 3}, 1)); }, {"conv2d", "weight", "float64[4,3,3]"});
  expect_error([&] { conv2d(x, test::uniform64({4, 2, 3, 3}, 1)); },
               {"conv2d", "float64[4,2,3,3]", "float64[1,3,5,5]", "input channels"});
  expect_error([&] { conv2d(x, w, Tensor(), conv_geometry(1, 0, 1, 2)); }, {"conv2d", "divisible by groups (2)"});
  expect_error([&] { conv2d(test::uniform64({1, 4, 5, 5}, 1), test::uniform64({3, 2, 3, 3}, 1), Tensor(),
                            conv_geometry(1, 0, 1, 2)); },
               {"conv2d", "output channels", "float64[3,2,3,3]"});
  expect_error([&] { conv2d(x, w, Tensor::zeros({3}, DType::f64)); }, {"conv2d", "bias must be [4]", "float64[3]"});
  expect_error([&] { conv2d(test::uniform64({1, 3, 2, 2}, 1), w); }, {"conv2d", "larger than the padded input"});
  expect_error([&] { conv2d(to_dtype(x, DType::f32), w); }, {"conv2d", "dtype mismatch", "float32[1,3,5,5]"});
  expect_error([&] { conv2d(Tensor::zeros({1, 3, 5, 5}, DType::i64), Tensor::zeros({4, 3, 3, 3}, DType::i64)); },
               {"conv2d", "float32 or float64"});
  expect_error([&] { conv2d(x, w, Tensor(), conv_geometry(0)); }, {"conv2d", "stride must be >= 1"});
  expect_error([&] { conv2d(x, w, Tensor(), geo(1, 1, -1, 0, 1, 1, 1)); }, {"conv2d", "padding must be >= 0"});
  expect_error([&] { conv_transpose2d(x, test::uniform64({2, 3, 3, 3}, 1)); },
               {"conv_transpose2d", "float64[2,3,3,3]", "input channels"});
  expect_error([&] { conv_transpose2d(x, test::uniform64({3, 2, 3, 3}, 1), Tensor(), 2, 0, 2); },
               {"conv_transpose2d", "output_padding", "smaller than stride"});
  expect_error([&] { conv_transpose2d(test::uniform64({1, 3, 1, 1}, 1), test::uniform64({3, 2, 3, 3}, 1), Tensor(),
                                      1, 2); },
               {"conv_transpose2d", "output size"});
  expect_error([&] { conv2d_input_grad(test::uniform64({1, 4, 2, 3}, 1), w, x.shape()); },
               {"conv2d_input_grad", "float64[1,4,2,3]", "[1,4,3,3]"});
  expect_error([&] { conv2d_weight_grad(x, test::uniform64({1, 4, 3, 2}, 1), w.shape()); },
               {"conv2d_weight_grad", "float64[1,4,3,2]"});
}

TEST(Conv2d, BackendSetting) {
  const ConvBackend before = conv_backend();
  set_conv_backend(ConvBackend::reference);
  EXPECT_EQ(conv_backend(), ConvBackend::reference);
  Tensor x = test::uniform64({1, 2, 4, 4}, 1, -1, 1, false), w = test::uniform64({2, 2, 3, 3}, 2, -1, 1, false);
  expect_values(conv2d(x, w), direct_forward(x, w, {}), 1e-12);
  set_conv_backend(ConvBackend::onednn);
  EXPECT_EQ(conv_backend(), ConvBackend::onednn);
  set_conv_backend(before);
}

}  // namespace
}  // namespace hf
