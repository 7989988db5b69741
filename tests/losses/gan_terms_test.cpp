// Hinge and LSGAN terms on known logits (spec §4.3, §4.5), averaged over scales; feature matching's value and
// that the real features get no gradient; first and second gradients of the terms.
#include <gtest/gtest.h>

#include "framework/autograd/engine.h"
#include "framework/core/error.h"
#include "losses/feature_matching.h"
#include "losses/multiscale_gan.h"
#include "tests/support/op_check.h"

namespace hf::losses {
namespace {

TEST(GanTerms, HingeOnKnownLogits) {
  const Tensor x = test::t64({-2, -0.5, 0.5, 2}, {1, 1, 2, 2});
  // D real: relu(1 - x) = 3, 1.5, 0.5, 0 -> 1.25; D fake: relu(1 + x) = 0, 0.5, 1.5, 3 -> 1.25; G: -mean = 0.
  EXPECT_NEAR(d_real_loss(x, GanMode::hinge).item(), 1.25, 1e-12);
  EXPECT_NEAR(d_fake_loss(x, GanMode::hinge).item(), 1.25, 1e-12);
  EXPECT_NEAR(g_loss(x, GanMode::hinge).item(), 0.0, 1e-12);
  const Tensor y = test::t64({3, 1}, {1, 1, 1, 2});
  EXPECT_NEAR(g_loss(y, GanMode::hinge).item(), -2.0, 1e-12);
  EXPECT_NEAR(d_real_loss(y, GanMode::hinge).item(), 0.0, 1e-12);
  // Over two scales: the mean of each scale's term.
  EXPECT_NEAR(g_loss(std::vector<Tensor>{x, y}, GanMode::hinge).item(), -1.0, 1e-12);
  EXPECT_NEAR(d_fake_loss(std::vector<Tensor>{x, y}, GanMode::hinge).item(), (1.25 + 3.0) / 2, 1e-12);
}

TEST(GanTerms, LeastSquaresOnKnownLogits) {
  const Tensor x = test::t64({0, 1, 2, -1}, {1, 1, 2, 2});
  // (x - 1)^2 = 1, 0, 1, 4 -> 1.5; x^2 = 0, 1, 4, 1 -> 1.5.
  EXPECT_NEAR(d_real_loss(x, GanMode::ls).item(), 1.5, 1e-12);
  EXPECT_NEAR(d_fake_loss(x, GanMode::ls).item(), 1.5, 1e-12);
  EXPECT_NEAR(g_loss(x, GanMode::ls).item(), 1.5, 1e-12);
  EXPECT_NEAR(d_fake_loss(test::t64({0.5}, {1}), GanMode::ls).item(), 0.25, 1e-12);
  EXPECT_EQ(parse_gan_mode("ls"), GanMode::ls);
  test::expect_error([] { parse_gan_mode("vanilla"); }, "hinge or ls, got 'vanilla'");
}

TEST(GanTerms, Gradients) {
  const Tensor x = test::away_from_zero64({2, 1, 2, 3}, 3, 0.1, 0.9);  // |x| < 1 away from the hinge kinks at +-1
  for (GanMode m : {GanMode::hinge, GanMode::ls}) {
    test::expect_gradients("d_real", [&](const Tensors& in) { return Tensors{d_real_loss(in[0], m)}; }, {x});
    test::expect_gradients("d_fake", [&](const Tensors& in) { return Tensors{d_fake_loss(in[0], m)}; }, {x});
    test::expect_gradients("g", [&](const Tensors& in) { return Tensors{g_loss(in[0], m)}; }, {x});
  }
}

TEST(FeatureMatching, ValueAndDetachedReal) {
  // Scale 0: features a (fake) vs b (real), then logits (ignored); scale 1: one feature, then logits.
  const Tensor fa = test::t64({1, 2}, {1, 2}).set_requires_grad(true);
  const Tensor ra = test::t64({0, 0}, {1, 2}).set_requires_grad(true);
  const Tensor fb = test::t64({3}, {1, 1}), rb = test::t64({1}, {1, 1});
  const Tensor logit = test::t64({100}, {1, 1}), other = test::t64({-100}, {1, 1});
  const Tensor loss = feature_matching_loss({{fa, fb, logit}, {fb, logit}}, {{ra, rb, other}, {rb, other}});
  // scale 0: L1 1.5 + 2; scale 1: 2 -> 5.5 / 2 scales.
  EXPECT_NEAR(loss.item(), 2.75, 1e-12);
  const Tensors g = grad({loss}, {fa, ra}, {}, false, std::nullopt, /*allow_unused=*/true);
  test::expect_values(g[0], {0.25, 0.25});
  EXPECT_FALSE(g[1].defined());  // the real features are detached
  test::expect_error([&] { feature_matching_loss({{fa, logit}}, {}); }, "1 fake scales against 0 real");
}

}  // namespace
}  // namespace hf::losses
