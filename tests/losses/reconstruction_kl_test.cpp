// L1/L2 reconstruction and the Gaussian KL (spec §2.2): values by hand, gradients by central differences.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/ops/ops.h"
#include "losses/kl.h"
#include "losses/reconstruction.h"
#include "tests/support/op_check.h"

namespace hf::losses {
namespace {

TEST(ReconstructionLoss, ValuesByHand) {
  const Tensor p = test::t64({1, 2, 3, 4}, {2, 2}), t = test::t64({0, 2, 5, 3}, {2, 2});
  EXPECT_DOUBLE_EQ(l1_loss(p, t).item(), (1 + 0 + 2 + 1) / 4.0);
  EXPECT_DOUBLE_EQ(l2_loss(p, t).item(), (1 + 0 + 4 + 1) / 4.0);
  test::expect_error([&] { l1_loss(p, test::t64({1, 2}, {2})); }, {"l1_loss", "same shape", "float64[2]"});
}

TEST(ReconstructionLoss, Gradients) {
  const Tensors in{test::uniform64({3, 4}, 1), test::uniform64({3, 4}, 2, 2.0, 3.0)};  // |p - t| > 1: no kink
  test::expect_gradients("l1_loss", [](const Tensors& x) { return Tensors{l1_loss(x[0], x[1])}; }, in);
  test::expect_gradients("l2_loss", [](const Tensors& x) { return Tensors{l2_loss(x[0], x[1])}; }, in);
}

TEST(KlDivergence, ValuesByHand) {
  // N(0, 1) has no divergence; one sample with mu = 1, logvar = 0 has 1/2; with logvar = log 2: -1/2 (1 + log 2 - 2).
  EXPECT_DOUBLE_EQ(kl_divergence(test::t64({0, 0}, {1, 2}), test::t64({0, 0}, {1, 2})).item(), 0.0);
  const double l2 = std::log(2.0);
  const double want = (0.5 * 1 + (-0.5) * (1 + l2 - 2)) / 2.0;  // two samples, batch mean
  EXPECT_NEAR(kl_divergence(test::t64({1, 0}, {2, 1}), test::t64({0, l2}, {2, 1})).item(), want, 1e-14);
  test::expect_error([] { kl_divergence(test::t64({1, 0}, {2, 1}), test::t64({0, 0}, {1, 2})); },
                     {"kl_divergence", "[B, D]"});
}

TEST(KlDivergence, Gradients) {
  const Tensors in{test::uniform64({3, 4}, 3), test::uniform64({3, 4}, 4)};
  test::expect_gradients("kl_divergence", [](const Tensors& x) { return Tensors{kl_divergence(x[0], x[1])}; }, in);
}

}  // namespace
}  // namespace hf::losses
