// The StyleGAN2 blocks of the texture generator G (issue 11; spec §3.8 "Tests"): demodulation keeps unit
// variance, minibatch std against a hand computation, the R1 and path-length penalties' gradients with respect to
// the weights (double backward) against central differences in float64, shapes and num_ws, and the unconditioned
// ablation having no z_g inputs at all.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "framework/autograd/grad_mode.h"
#include "framework/ops/ops.h"
#include "losses/path_length.h"
#include "losses/r1.h"
#include "models/stylegan2/bias_act.h"
#include "models/stylegan2/discriminator.h"
#include "models/stylegan2/minibatch_std.h"
#include "models/stylegan2/modulated_conv.h"
#include "models/stylegan2/texture_checkpoint.h"
#include "models/stylegan2/texture_generator.h"
#include "tests/support/op_check.h"

namespace hf::stylegan2 {
namespace {

// The tiniest networks: 8x8, 4-8 channels, 1-layer mappings.
StyleGan2Options tiny_options(const std::string& conditioning = "zg") {
  StyleGan2Options o;
  o.conditioning = conditioning;
  o.z_dim = 3;
  o.w_dim = 4;
  o.mapping_layers = 1;
  o.d_mapping_layers = 1;
  o.channel_base = 32;
  o.channel_max = 4;
  o.mbstd_group = 2;
  return o;
}

// d(loss)/d(entry) by central differences for a few entries of each parameter, against the analytic gradients.
void expect_parameter_gradients(Module& m, const std::function<Tensor()>& loss, const std::string& what,
                                int per_param = 2) {
  const NamedTensors params = m.named_parameters();
  std::vector<Tensor> leaves;
  for (const auto& [n, p] : params) leaves.push_back(p);
  const Tensors g = grad({loss()}, leaves, {}, false, std::nullopt, true);
  const double eps = 1e-6;
  int checked = 0;
  for (size_t i = 0; i < params.size(); ++i) {
    const Tensor& p = params[i].second;
    for (int k = 0; k < per_param && k < p.numel(); ++k) {
      const int64_t e = (k * 7919 + static_cast<int64_t>(i) * 31) % p.numel();
      double* d = p.data<double>() + e;
      const double saved = *d;
      { NoGradGuard ng; *d = saved + eps; p.bump_version(); }
      const double up = loss().item();
      { NoGradGuard ng; *d = saved - eps; p.bump_version(); }
      const double down = loss().item();
      { NoGradGuard ng; *d = saved; p.bump_version(); }
      const double numeric = (up - down) / (2 * eps);
      const double analytic = g[i].defined() ? g[i].contiguous_copy().data<double>()[e] : 0.0;
      EXPECT_NEAR(analytic, numeric, 1e-6 + 1e-4 * std::abs(numeric))
          << what << ": parameter " << params[i].first << " element " << e;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10) << what;
}

TEST(ModulatedConv, DemodulationKeepsUnitVariance) {
  Generator gen(3, 1);
  const int64_t N = 4, I = 32, O = 16, R = 16;
  const Tensor x = Tensor::randn({N, I, R, R}, gen);
  const Tensor w = Tensor::randn({O, I, 3, 3}, gen) * 0.7;
  const Tensor s = Tensor::rand({N, I}, gen) * 2.0 + 0.2;  // styles around the affine's initial 1
  NoGradGuard ng;
  const Tensor y = modulated_conv2d(x, w, s, Tensor(), true, Tensor(), 1, 1);
  // Interior pixels (no zero padding in their window): the variance over (n, pixels) of every output channel.
  const Tensor inner = slice(slice(y, 2, 1, R - 1), 3, 1, R - 1);
  const std::vector<double> v = var(inner, {0, 2, 3}).to_double_vector();
  double mean_v = 0;
  for (double e : v) {
    EXPECT_GT(e, 0.75);
    EXPECT_LT(e, 1.3);
    mean_v += e / static_cast<double>(v.size());
  }
  EXPECT_NEAR(mean_v, 1.0, 0.08);
  // Without demodulation the scale follows the weights and styles (here far from 1).
  const Tensor raw = modulated_conv2d(x, w, s, Tensor(), false, Tensor(), 1, 1);
  EXPECT_GT(var(raw, {}).item(), 5.0);
}

// First and second gradients of the demodulated convolution with noise (the fused x * d + noise) in float64, with
// respect to the input, weight, styles and noise.
TEST(ModulatedConv, GradientsWithNoise) {
  const Tensor x = test::uniform64({2, 2, 4, 4}, 41);
  const Tensor w = test::uniform64({3, 2, 3, 3}, 42);
  const Tensor s = test::uniform64({2, 2}, 43, 0.5, 1.5);
  const Tensor n = test::uniform64({2, 1, 4, 4}, 44);
  test::expect_gradients("modulated_conv2d with noise", [](const Tensors& in) {
    return Tensors{modulated_conv2d(in[0], in[1], in[2], in[3], true, Tensor(), 1, 1)};
  }, {x, w, s, n});
}

TEST(ModulatedConv, DemodulationCoefficientsMatchTheModulatedWeight) {
  const Tensor w = test::uniform64({3, 2, 3, 3}, 5, -1, 1, false);
  const Tensor s = test::uniform64({2, 2}, 6, 0.5, 1.5, false);
  const Tensor d = demodulation_coefficients(w, s);
  for (int64_t n = 0; n < 2; ++n)
    for (int64_t o = 0; o < 3; ++o) {
      double acc = 0;
      for (int64_t i = 0; i < 2; ++i)
        for (int64_t k = 0; k < 9; ++k) {
          const double v = w.data<double>()[(o * 2 + i) * 9 + k] * s.data<double>()[n * 2 + i];
          acc += v * v;
        }
      EXPECT_NEAR(d.data<double>()[n * 3 + o], 1.0 / std::sqrt(acc + 1e-8), 1e-12);
    }
}

// The fused bias_act gives exactly what add, leaky_relu and the gain's product give one after the other, for a
// row-major and a channels-last input (whose layout it keeps).
TEST(BiasAct, MatchesTheComposition) {
  Generator gen(9, 1);
  const Tensor nhwc = Tensor::randn({2, 5, 4, 3}, gen);
  const Tensor b = Tensor::randn({3}, gen);
  for (const Tensor& x : {contiguous(permute(nhwc, {0, 3, 1, 2})), permute(nhwc, {0, 3, 1, 2})}) {
    const Tensor want = leaky_relu(x + reshape(b, {1, 3, 1, 1}), 0.2) * (std::sqrt(2.0) * 0.5);
    const Tensor got = bias_act(x, b, Activation::lrelu, 0.5);
    EXPECT_EQ(got.strides(), x.strides());
    EXPECT_EQ(got.to_double_vector(), want.to_double_vector());
    EXPECT_EQ(bias_act(x, b, Activation::linear, 2.0).to_double_vector(),
              ((x + reshape(b, {1, 3, 1, 1})) * 2.0).to_double_vector());
  }
}

// First and second gradients in float64 (the R1 penalty differentiates D's bias_act twice), inputs away from the
// kink at x + b = 0.
TEST(BiasAct, Gradients) {
  const Tensor x = test::away_from_zero64({2, 3, 2, 2}, 31, 0.2);
  const Tensor b = test::uniform64({3}, 32, -0.1, 0.1);
  for (Activation act : {Activation::lrelu, Activation::linear})
    test::expect_gradients(act == Activation::lrelu ? "bias_act lrelu" : "bias_act linear",
                           [act](const Tensors& in) { return Tensors{bias_act(in[0], in[1], act, 0.7)}; }, {x, b});
  test::expect_gradients("bias_act without bias",
                         [](const Tensors& in) { return Tensors{bias_act(in[0], Tensor(), Activation::lrelu)}; },
                         {test::away_from_zero64({3, 4}, 33, 0.1)});
}

TEST(MinibatchStd, MatchesHandComputation) {
  // N 4, group 2: groups are {0, 2} and {1, 3} (stylegan2-ada's reshape(G, -1, ...)).
  const int64_t N = 4, C = 2, H = 2, W = 3;
  const Tensor x = test::uniform64({N, C, H, W}, 11, -2, 2, false);
  const Tensor y = minibatch_std(x, 2, 1);
  ASSERT_EQ(y.shape(), (Shape{N, C + 1, H, W}));
  const double* p = x.data<double>();
  auto at = [&](int64_t n, int64_t c, int64_t h, int64_t w) { return p[((n * C + c) * H + h) * W + w]; };
  for (int64_t n = 0; n < N; ++n) {
    const int64_t a = n % 2, b = a + 2;
    double sd = 0;
    for (int64_t c = 0; c < C; ++c)
      for (int64_t h = 0; h < H; ++h)
        for (int64_t w = 0; w < W; ++w) {
          const double m = (at(a, c, h, w) + at(b, c, h, w)) / 2;
          const double v = ((at(a, c, h, w) - m) * (at(a, c, h, w) - m) + (at(b, c, h, w) - m) * (at(b, c, h, w) - m)) / 2;
          sd += std::sqrt(v + 1e-8) / static_cast<double>(C * H * W);
        }
    for (int64_t h = 0; h < H; ++h)
      for (int64_t w = 0; w < W; ++w) EXPECT_NEAR(y.data<double>()[((n * 3 + 2) * H + h) * W + w], sd, 1e-12);
    EXPECT_EQ(y.data<double>()[((n * 3 + 1) * H + 1) * W + 2], at(n, 1, 1, 2));
  }
  test::expect_error([&] { minibatch_std(x, 3, 1); }, {"batch 4", "group size 3"});
}

TEST(MinibatchStd, Gradients) {
  const Tensor x = test::uniform64({4, 2, 2, 2}, 12, -1, 1);
  test::expect_gradients("minibatch_std", [](const Tensors& in) { return Tensors{minibatch_std(in[0], 2, 1)}; }, {x});
}

TEST(StyleGan2Shapes, GeneratorAndDiscriminators) {
  Generator gen(1, 1);
  StyleGan2Options o = tiny_options();
  o.channel_base = 256;
  TextureGenerator G(o, 64, 5, gen);
  EXPECT_EQ(G.num_ws(), 10);  // spec §3.8: 64^2 -> num_ws 10
  Generator noise(2, 2);
  NoGradGuard ng;
  const Tensor img = G.forward(Tensor::randn({2, 3}, gen), Tensor::randn({2, 5}, gen), 1.0,
                               Noise{NoiseMode::random, &noise});
  EXPECT_EQ(img.shape(), (Shape{2, 4, 64, 64}));
  EXPECT_EQ(melanin_map(img).shape(), (Shape{2, 3, 64, 64}));
  EXPECT_EQ(detail_map(img).shape(), (Shape{2, 1, 64, 64}));
  Discriminator D({.c_dim = 5, .img_resolution = 64, .img_channels = 3, .channel_base = 256, .channel_max = 4,
                   .mapping_layers = 1, .mbstd_group_size = 2},
                  gen);
  EXPECT_EQ(D.forward(melanin_map(img), Tensor::randn({2, 5}, gen)).shape(), (Shape{2, 1}));
}

TEST(StyleGan2Shapes, ConstantNoiseIsReproducibleAndTruncationPullsToWAvg) {
  Generator gen(1, 1);
  TextureGenerator G(tiny_options(), 8, 2, gen);
  G.eval();
  NoGradGuard ng;
  const Tensor z = Tensor::randn({1, 3}, gen), c = Tensor::randn({1, 2}, gen);
  const Tensor a = G.forward(z, c, 1.0, Noise{NoiseMode::constant, nullptr});
  const Tensor b = G.forward(z, c, 1.0, Noise{NoiseMode::constant, nullptr});
  EXPECT_EQ(a.to_vector<float>(), b.to_vector<float>());
  // psi = 0 gives w_avg for every z.
  const Tensor w0 = G.map(z, c, 0.0);
  const Tensor w1 = G.map(Tensor::randn({1, 3}, gen), c, 0.0);
  EXPECT_EQ(w0.to_vector<float>(), w1.to_vector<float>());
}

TEST(StyleGan2Conditioning, NoneRemovesEveryZgInput) {
  Generator g1(1, 1), g2(1, 1);
  TextureGan zg(tiny_options("zg"), 8, 6, "abc", g1);
  TextureGan none(tiny_options("none"), 8, 6, "abc", g2);
  auto names = [](const Module& m) {
    std::vector<std::string> out;
    for (const auto& [n, t] : m.named_parameters()) out.push_back(n);
    return out;
  };
  const auto a = names(zg), b = names(none);
  auto has = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  EXPECT_TRUE(has(a, "G.mapping.embed.weight"));
  EXPECT_TRUE(has(a, "D_M.mapping.fc0.weight"));
  EXPECT_FALSE(has(b, "G.mapping.embed.weight"));
  for (const auto& n : b) EXPECT_EQ(n.find(".mapping.embed"), std::string::npos) << n;
  for (const auto& n : b) EXPECT_FALSE(n.rfind("D_", 0) == 0 && n.find(".mapping.") != std::string::npos) << n;
  EXPECT_LT(b.size(), a.size());
  EXPECT_EQ(none.z_g_dim, 0);
  // The unconditioned D's last FC gives the logit itself.
  EXPECT_EQ(none.D_MH->b4->out->out_features, 1);
  EXPECT_EQ(none.G->mapping->fcs[0]->in_features, 3);  // z_t alone
  EXPECT_EQ(zg.G->mapping->fcs[0]->in_features, 3 + 4);
}

TEST(StyleGan2R1, GradientWrtDiscriminatorWeightsMatchesFiniteDifferences) {
  Generator gen(4, 1);
  Discriminator D({.c_dim = 2, .img_resolution = 8, .img_channels = 2, .channel_base = 16, .channel_max = 3,
                   .mapping_layers = 1, .mbstd_group_size = 2},
                  gen, DType::f64);
  const Tensor reals = test::uniform64({2, 2, 8, 8}, 21, -1, 1, false);
  const Tensor c = test::uniform64({2, 2}, 22, -1, 1, false);
  auto loss = [&] {
    return mean(losses::r1_penalty([&](const Tensor& x) { return D.forward(x, c); }, reals));
  };
  EXPECT_GT(loss().item(), 0.0);
  expect_parameter_gradients(D, loss, "R1");
}

TEST(StyleGan2PathLength, GradientWrtGeneratorWeightsMatchesFiniteDifferences) {
  Generator gen(5, 1);
  TextureGenerator G(tiny_options(), 8, 2, gen, DType::f64);
  {  // noise strengths away from their initial 0, so their gradients are exercised too
    NoGradGuard ng;
    for (auto [n, p] : G.named_parameters())
      if (n.find("noise_strength") != std::string::npos) p.fill_(0.3);
  }
  const Tensor z = test::uniform64({2, 3}, 31, -1, 1, false);
  const Tensor c = test::uniform64({2, 2}, 32, -1, 1, false);
  auto loss = [&] {
    // The same projection y and constant noise at every evaluation; decay 0 keeps the running mean (detached, as
    // in stylegan2-ada) from moving with the weights, which central differences would otherwise see.
    Generator y_gen(9, 3);
    const Tensor ws = G.map(z, c);
    return mean(losses::path_length_penalty(
                    [&](const Tensor& w) { return G.synthesize(w, Noise{NoiseMode::constant, nullptr}); }, ws, 0.2,
                    0.0, y_gen)
                    .penalty);
  };
  EXPECT_GT(loss().item(), 0.0);
  expect_parameter_gradients(G, loss, "path length");
}

TEST(StyleGan2PathLength, RunningMeanIsLerped) {
  Generator gen(5, 1);
  TextureGenerator G(tiny_options(), 8, 2, gen, DType::f64);
  Tensor ws = test::uniform64({2, G.num_ws(), 4}, 41, -1, 1);
  Generator y_gen(9, 3);
  const losses::PathLength pl = losses::path_length_penalty(
      [&](const Tensor& w) { return G.synthesize(w, Noise{NoiseMode::none, nullptr}); }, ws, 1.0, 0.25, y_gen);
  const double m = mean(pl.lengths).item();
  EXPECT_NEAR(pl.mean, 1.0 + (m - 1.0) * 0.25, 1e-12);
  EXPECT_NEAR(pl.penalty.to_double_vector()[0], std::pow(pl.lengths.to_double_vector()[0] - pl.mean, 2), 1e-12);
}

}  // namespace
}  // namespace hf::stylegan2
