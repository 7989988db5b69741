#include <gtest/gtest.h>

#include <cmath>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/optim/adam.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_near;

// Parameters p = [1, -2, 0.5] (float64) and two gradients fed in turn.
Tensor make_param() { return Tensor::from_values({1.0, -2.0, 0.5}, {3}, DType::f64).set_requires_grad(); }
const std::vector<double> kGrad1{0.1, -0.3, 0.0}, kGrad2{0.2, 0.1, -0.4};

void set_grad(Tensor& p, const std::vector<double>& g) {
  p.set_grad(Tensor::from_vector<double>(g, {static_cast<int64_t>(g.size())}));
}

TEST(Adam, TwoStepsMatchTorchFormulas) {
  Tensor p = make_param();
  Adam adam({p}, {.lr = 0.1, .beta1 = 0.9, .beta2 = 0.999, .eps = 1e-8, .weight_decay = 0.1});
  // Step 1: g = grad + 0.1 p = [0.2, -0.5, 0.05]; m = 0.1 g, v = 0.001 g^2; the bias corrections 0.1 and
  // 0.001 make m_hat = g, sqrt(v_hat) = |g|, so p -= 0.1 g / (|g| + 1e-8): 1 - 0.1 * 0.2/(0.2 + 1e-8) ...
  set_grad(p, kGrad1);
  adam.step();
  expect_near(p.to_double_vector(), {1 - 0.1 * 0.2 / (0.2 + 1e-8), -2 + 0.1 * 0.5 / (0.5 + 1e-8),
                                     0.5 - 0.1 * 0.05 / (0.05 + 1e-8)});
  expect_near(p.to_double_vector(), {0.9000000049999998, -1.900000002, 0.400000019999996});
  // Step 2 (g = grad + 0.1 p, m = 0.9 m + 0.1 g, v = 0.999 v + 0.001 g^2, p -= 0.1/(1 - 0.9^2) m /
  // (sqrt(v / (1 - 0.999^2)) + eps)), evaluated in float64 from those formulas.
  set_grad(p, kGrad2);
  adam.step();
  expect_near(p.to_double_vector(), {0.8007033204010472, -1.8208660279734434, 0.4644935329266791});
  SavedState s = adam.state();
  ASSERT_EQ(s.tensors.size(), 2u);
  EXPECT_EQ(s.tensors[0].first, "0.exp_avg");
  EXPECT_EQ(s.tensors[1].first, "0.exp_avg_sq");
  expect_near(s.tensors[0].second.to_double_vector(), {0.04700000004999999, -0.054000000019999994, -0.03149999980000004});
  expect_near(s.tensors[1].second.to_double_vector(), {0.0001240600002900001, 0.00025785000003600023, 0.0001320974985600004},
              1e-15);
  ASSERT_EQ(s.counters.size(), 1u);
  EXPECT_EQ(s.counters[0], (std::pair<std::string, int64_t>{"0.step", 2}));
}

TEST(Adam, StyleGanBetasZeroFirstMoment) {
  Tensor p = make_param();
  Adam adam({p}, {.lr = 0.0025, .beta1 = 0.0, .beta2 = 0.99});
  set_grad(p, kGrad1);
  adam.step();
  // beta1 = 0: m = g, and a zero gradient leaves the parameter where it is.
  expect_near(p.to_double_vector(), {0.99750000025, -1.9975000000833334, 0.5});
  set_grad(p, kGrad2);
  adam.step();
  expect_near(p.to_double_vector(), {0.9943424792887793, -1.9986202881249535, 0.5035266838705414});
}

TEST(Adam, LazyRegularizationCorrection) {
  AdamOptions g = AdamOptions{.lr = 0.0025, .beta1 = 0.0, .beta2 = 0.99}.lazy_regularization(4);
  // r = 4/5: lr 0.0025 * 0.8, betas 0^0.8 and 0.99^0.8.
  EXPECT_DOUBLE_EQ(g.lr, 0.002);
  EXPECT_DOUBLE_EQ(g.beta1, 0.0);
  EXPECT_NEAR(g.beta2, 0.9919919678228657, 1e-15);
  AdamOptions d = AdamOptions{.lr = 0.0025, .beta1 = 0.5, .beta2 = 0.99, .eps = 1e-6}.lazy_regularization(16);
  EXPECT_NEAR(d.lr, 0.0025 * 16.0 / 17.0, 1e-18);
  EXPECT_NEAR(d.beta1, std::pow(0.5, 16.0 / 17.0), 1e-15);
  EXPECT_NEAR(d.beta2, 0.9905854573074332, 1e-15);
  EXPECT_EQ(d.eps, 1e-6);
  EXPECT_THROW(AdamOptions{}.lazy_regularization(0), Error);
}

TEST(Adam, SkipsParamsWithoutGradAndZeroGradClears) {
  Tensor a = make_param(), b = make_param();
  Adam adam({a, b}, {.lr = 0.1});
  set_grad(a, kGrad1);
  adam.step();
  EXPECT_EQ(b.to_double_vector(), (std::vector<double>{1.0, -2.0, 0.5}));
  SavedState s = adam.state();
  EXPECT_EQ(s.counters[1], (std::pair<std::string, int64_t>{"1.step", 0}));
  EXPECT_EQ(s.tensors.size(), 2u);  // only parameter 0 has moments
  adam.zero_grad();
  EXPECT_FALSE(a.grad().defined());
}

TEST(Adam, StateRoundTripResumesExactly) {
  Tensor p = make_param(), q = make_param();
  Adam first({p}, {.lr = 0.05, .weight_decay = 0.01});
  set_grad(p, kGrad1);
  first.step();
  first.set_lr(0.02);
  SavedState saved = first.state();
  // A fresh optimiser on a copy of the parameter, resumed from the saved state.
  {
    NoGradGuard ng;
    q.copy_(p);
  }
  Adam second({q}, {.lr = 0.05, .weight_decay = 0.01});
  second.load_state(saved);
  EXPECT_EQ(second.lr(), 0.02);
  set_grad(p, kGrad2);
  set_grad(q, kGrad2);
  first.step();
  second.step();
  EXPECT_EQ(p.to_double_vector(), q.to_double_vector());
}

TEST(Adam, BadStateAndOptionsAreErrors) {
  Tensor p = make_param();
  Adam adam({p});
  SavedState bad;
  bad.tensors.emplace_back("0.exp_avg", Tensor::zeros({4}, DType::f64));
  bad.tensors.emplace_back("3.exp_avg", Tensor::zeros({3}, DType::f64));
  bad.tensors.emplace_back("0.momentum_buffer", Tensor::zeros({3}, DType::f64));
  bad.counters.emplace_back("0.steps", 1);
  try {
    adam.load_state(bad);
    ADD_FAILURE() << "expected hf::Error";
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("5 problem(s)"), std::string::npos) << m;
    EXPECT_NE(m.find("'0.exp_avg' is float64[4]"), std::string::npos) << m;
    EXPECT_NE(m.find("'3.exp_avg'"), std::string::npos) << m;
    EXPECT_NE(m.find("keeps no 'momentum_buffer'"), std::string::npos) << m;
    EXPECT_NE(m.find("'0.steps'"), std::string::npos) << m;
    EXPECT_NE(m.find("missing counter '0.step'"), std::string::npos) << m;
  }
  // The state of a two-parameter optimiser does not fit a one-parameter one, nor the reverse.
  Tensor q = make_param();
  Adam two({p, q});
  SavedState from_two = two.state(), from_one = adam.state();
  EXPECT_THROW(adam.load_state(from_two), Error);  // unexpected counter '1.step'
  try {
    two.load_state(from_one);
    ADD_FAILURE() << "expected hf::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing counter '1.step'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Adam({p}, {.beta1 = 1.0}), Error);
  EXPECT_THROW(Adam({p}, {.lr = -1}), Error);
  EXPECT_THROW(Adam({p, p}), Error);
  EXPECT_THROW(Adam(std::vector<Tensor>{}), Error);
}

}  // namespace
}  // namespace hf
