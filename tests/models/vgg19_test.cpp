// VGG19 and the perceptual term (issue 13; spec §7.2; models/vgg19), against fixtures from
// scripts/make_vgg19_fixtures.py (torchvision's own vgg19 `features` at block-1 width 4, random weights, saved as
// torchvision's file is and converted by scripts/convert_weights.py --kind vgg19): the converted file loads by
// torchvision's names; the features before ReLU of conv1_2 ... conv5_4 and their gradient in x match torch; BasicSR's
// PerceptualLoss (3 and 1 channels) and its gradient match; a training step with the term lowers it; bad files and
// inputs are errors.
#include <gtest/gtest.h>

#include "framework/autograd/engine.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "framework/ops/shape.h"
#include "framework/optim/adam.h"
#include "models/superres/rrdbnet.h"
#include "models/vgg19/perceptual_loss.h"
#include "models/vgg19/vgg19.h"
#include "tests/support/fixtures.h"
#include "tests/support/op_check.h"

namespace hf::vgg19 {
namespace {

const std::vector<std::string> kLayers{"conv1_2", "conv2_2", "conv3_4", "conv4_4", "conv5_4"};

std::filesystem::path converted() { return test::fixtures_dir() / "vgg19" / "converted.h5"; }

// The converted fixture's network in `dtype` (loaded once in float32, copied by name).
std::shared_ptr<Vgg19Features> fixture_net(DType dtype) {
  const LoadedVgg19 loaded = load_vgg19(converted());
  if (dtype == DType::f32) return loaded.net;
  Generator unused(0, 0);
  auto net = std::make_shared<Vgg19Features>(loaded.net->width(), unused, dtype);
  net->load_state_dict(loaded.net->state_dict());
  net->eval();
  net->requires_grad_(false);
  return net;
}

TEST(Vgg19, TorchvisionNamesAtFullWidth) {
  Generator gen(1);
  const Vgg19Features net(kWidth, gen);
  const NamedTensors p = net.named_parameters();
  ASSERT_EQ(p.size(), 32u);
  EXPECT_EQ(p.front().first, "features.0.weight");
  EXPECT_EQ(p.front().second.shape(), (Shape{64, 3, 3, 3}));
  EXPECT_EQ(p[15].first, "features.16.bias");  // conv3_4
  EXPECT_EQ(p.back().first, "features.34.bias");
  EXPECT_EQ(p.back().second.shape(), (Shape{512}));
  int64_t n = 0;
  for (const auto& [name, t] : p) n += t.numel();
  EXPECT_EQ(n, 20024384);  // torchvision's vgg19 without its classifier
}

TEST(Vgg19Parity, ConvertedFileGivesTorchsFeatures) {
  const LoadedVgg19 loaded = load_vgg19(converted());
  EXPECT_EQ(loaded.net->width(), 4);
  EXPECT_FALSE(loaded.params_sha256.empty());
  for (const auto& [name, t] : loaded.net->named_parameters()) EXPECT_FALSE(t.requires_grad()) << name;
  const test::Fixture fx = test::Fixture::named("vgg19/features");
  test::for_each_float_dtype([&](DType dtype) {
    SCOPED_TRACE(dtype_name(dtype));
    const test::Tolerance tol = test::parity_tolerance(dtype);
    const auto net = fixture_net(dtype);
    const Tensor x = fx.get("x", dtype).set_requires_grad(true);
    const std::vector<Tensor> outs = net->forward(x, kLayers);
    ASSERT_EQ(static_cast<int64_t>(outs.size()), fx.integer("num_outputs"));
    Tensor objective;
    for (size_t i = 0; i < outs.size(); ++i) {
      test::expect_close(kLayers[i], outs[i], fx.get("out:" + std::to_string(i)), tol);
      const Tensor term = sum(outs[i] * fx.get("g:" + std::to_string(i), dtype));
      objective = objective.defined() ? objective + term : term;
    }
    test::expect_close("gradient in x", grad({objective}, {x})[0], fx.get("grad:x"), tol);
  });
}

TEST(Vgg19Parity, PerceptualLossMatchesBasicSR) {
  const test::Fixture fx = test::Fixture::named("vgg19/perceptual");
  test::for_each_float_dtype([&](DType dtype) {
    SCOPED_TRACE(dtype_name(dtype));
    const test::Tolerance tol = test::parity_tolerance(dtype);
    const PerceptualLoss loss(fixture_net(dtype));
    for (const std::string s : {"", "1"}) {  // RGB, and a 1-channel map as grey RGB
      const Tensor x = fx.get("x" + s, dtype).set_requires_grad(true);
      const Tensor l = loss(x, fx.get("gt" + s, dtype));
      test::expect_close("loss" + s, reshape(l, {1}), fx.get("loss" + s), tol);
      test::expect_close("gradient in x" + s, grad({l}, {x})[0], fx.get("grad:x" + s), tol);
    }
  });
}

TEST(Vgg19, ATrainingStepWithTheTermLowersIt) {
  const auto vgg = fixture_net(DType::f32);
  const PerceptualLoss loss(vgg);
  Generator gen(7);
  superres::Rrdbnet g(3, 3, {.scale = 4, .num_feat = 8, .num_block = 1, .num_grow_ch = 4}, gen);
  const Tensor lo = Tensor::rand({2, 3, 8, 8}, gen), hi = Tensor::rand({2, 3, 32, 32}, gen);
  Adam adam(g.parameters(), {.lr = 1e-3});
  const Tensor before = loss(g.forward(lo), hi);
  adam.zero_grad();
  before.backward();
  for (const auto& [name, t] : g.named_parameters()) ASSERT_TRUE(t.grad().defined()) << name;  // through the VGG
  for (const auto& [name, t] : vgg->named_parameters()) EXPECT_FALSE(t.grad().defined()) << name;  // frozen
  adam.step();
  EXPECT_LT(loss(g.forward(lo), hi).item(), before.item());
}

TEST(Vgg19, BadFilesAndInputsAreErrors) {
  test::expect_error([] { load_vgg19(test::fixtures_dir() / "superres" / "converted_srvgg_x4.h5"); },
                     {"converted_srvgg_x4.h5", "'srvgg'", "--kind vgg19"});
  test::expect_error([] { load_vgg19(test::fixtures_dir() / "vgg19" / "missing.h5"); }, "missing.h5");
  const auto net = fixture_net(DType::f32);
  test::expect_error([&] { net->forward(Tensor::zeros({1, 3, 8, 8}), kLayers); }, {"conv5_4", "at least 16"});
  test::expect_error([&] { net->forward(Tensor::zeros({1, 3, 16, 16}), {"conv6_1"}); }, "conv6_1");
  const PerceptualLoss loss(net);
  test::expect_error([&] { loss(Tensor::zeros({1, 2, 16, 16}), Tensor::zeros({1, 2, 16, 16})); }, "1 or 3");
  test::expect_error([&] { loss(Tensor::zeros({1, 3, 16, 16}), Tensor::zeros({1, 3, 32, 32})); }, "shape");
}

}  // namespace
}  // namespace hf::vgg19
