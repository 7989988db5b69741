#include <gtest/gtest.h>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/optim/sgd.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_near;

Tensor make_param() { return Tensor::from_values({1.0, -2.0, 0.5}, {3}, DType::f64).set_requires_grad(); }
const std::vector<double> kGrad1{0.1, -0.3, 0.0}, kGrad2{0.2, 0.1, -0.4};

void set_grad(Tensor& p, const std::vector<double>& g) {
  p.set_grad(Tensor::from_vector<double>(g, {static_cast<int64_t>(g.size())}));
}

std::vector<double> two_steps(const SGDOptions& o, std::vector<double>* after_first = nullptr) {
  Tensor p = make_param();
  SGD sgd({p}, o);
  set_grad(p, kGrad1);
  sgd.step();
  if (after_first) *after_first = p.to_double_vector();
  set_grad(p, kGrad2);
  sgd.step();
  return p.to_double_vector();
}

TEST(SGD, PlainStepsAreLrTimesGrad) {
  std::vector<double> first;
  auto p = two_steps({.lr = 0.1}, &first);
  expect_near(first, {0.99, -1.97, 0.5});
  expect_near(p, {0.97, -1.98, 0.54});
}

TEST(SGD, MomentumDampeningWeightDecay) {
  std::vector<double> first;
  auto p = two_steps({.lr = 0.1, .momentum = 0.9, .dampening = 0.1, .weight_decay = 0.01}, &first);
  // Step 1: g = grad + 0.01 p = [0.11, -0.32, 0.005]; the buffer starts as g (no dampening on the first step).
  expect_near(first, {0.989, -1.968, 0.4995});
  // Step 2: g = [0.2 + 0.00989, 0.1 - 0.01968, -0.4 + 0.004995]; buf = 0.9 buf + 0.9 g; p -= 0.1 buf.
  expect_near(p, {0.989 - 0.1 * (0.9 * 0.11 + 0.9 * 0.20989), -1.968 - 0.1 * (0.9 * -0.32 + 0.9 * 0.08032),
                  0.4995 - 0.1 * (0.9 * 0.005 + 0.9 * -0.395005)});
  expect_near(p, {0.9602099, -1.9464288, 0.53460045});
}

TEST(SGD, Nesterov) {
  std::vector<double> first;
  auto p = two_steps({.lr = 0.1, .momentum = 0.9, .weight_decay = 0.01, .nesterov = true}, &first);
  // Step 1: buf = g = [0.11, -0.32, 0.005]; p -= 0.1 (g + 0.9 buf) = 0.1 * 1.9 g.
  expect_near(first, {1 - 0.19 * 0.11, -2 + 0.19 * 0.32, 0.5 - 0.19 * 0.005});
  expect_near(p, {0.93032971, -1.92859552, 0.573696805});
}

TEST(SGD, StateRoundTripAndErrors) {
  Tensor p = make_param(), q = make_param();
  SGD a({p}, {.lr = 0.1, .momentum = 0.9});
  set_grad(p, kGrad1);
  a.step();
  SavedState s = a.state();
  ASSERT_EQ(s.tensors.size(), 1u);
  EXPECT_EQ(s.tensors[0].first, "0.momentum_buffer");
  {
    NoGradGuard ng;
    q.copy_(p);
  }
  SGD b({q}, {.lr = 0.1, .momentum = 0.9});
  b.load_state(s);
  set_grad(p, kGrad2);
  set_grad(q, kGrad2);
  a.step();
  b.step();
  EXPECT_EQ(p.to_double_vector(), q.to_double_vector());
  EXPECT_THROW(SGD({p}, {.nesterov = true}), Error);
  EXPECT_THROW(SGD({p}, {.momentum = 0.9, .dampening = 0.5, .nesterov = true}), Error);
  SavedState adam_like;
  adam_like.tensors.emplace_back("0.exp_avg", Tensor::zeros({3}, DType::f64));
  EXPECT_THROW(b.load_state(adam_like), Error);
}

TEST(SGD, Float32ParametersAndGradOfOtherLayout) {
  Tensor p = Tensor::from_values({1, 2, 3, 4}, {2, 2}).set_requires_grad();
  SGD sgd({p}, {.lr = 0.5});
  // A transposed (non-contiguous) gradient is read by index, not by memory order.
  Tensor gt = Tensor::from_values({1, 3, 2, 4}, {2, 2});
  Tensor g = Tensor::make_view(gt.storage(), 0, {2, 2}, {1, 2}, DType::f32);
  p.set_grad(g);
  sgd.step();
  EXPECT_EQ(p.to_vector<float>(), (std::vector<float>{0.5, 1, 1.5, 2}));
}

}  // namespace
}  // namespace hf
