#include <gtest/gtest.h>

#include "framework/core/error.h"
#include "framework/optim/lr_scheduler.h"
#include "framework/optim/sgd.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_near;

std::vector<double> lrs(LRScheduler& s, Optimizer& o, int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) {
    s.step();
    out.push_back(o.lr());
  }
  return out;
}

TEST(LRScheduler, StepLRSequence) {
  Tensor p = Tensor::zeros({2}).set_requires_grad();
  SGD sgd({p}, {.lr = 1.0});
  StepLR sched(sgd, 2, 0.5);
  EXPECT_EQ(sched.lr_at(0), 1.0);
  expect_near(lrs(sched, sgd, 7), {1.0, 0.5, 0.5, 0.25, 0.25, 0.125, 0.125}, 1e-15);
  EXPECT_EQ(sched.last_epoch(), 7);
  EXPECT_THROW(StepLR(sgd, 0), Error);
}

TEST(LRScheduler, ExponentialLRSequence) {
  Tensor p = Tensor::zeros({2}).set_requires_grad();
  SGD sgd({p}, {.lr = 0.1});
  ExponentialLR sched(sgd, 0.9);
  expect_near(lrs(sched, sgd, 3), {0.09, 0.081, 0.0729}, 1e-15);
  EXPECT_NEAR(sched.last_lr(), 0.0729, 1e-15);
}

TEST(LRScheduler, MultiStepLRSequence) {
  Tensor p = Tensor::zeros({2}).set_requires_grad();
  SGD sgd({p}, {.lr = 1.0});
  MultiStepLR sched(sgd, {2, 5}, 0.5);
  EXPECT_EQ(sched.lr_at(0), 1.0);
  expect_near(lrs(sched, sgd, 6), {1.0, 0.5, 0.5, 0.5, 0.25, 0.25}, 1e-15);
  SGD other({p}, {.lr = 1.0});
  MultiStepLR none(other, {}, 0.5);
  EXPECT_EQ(none.lr_at(1000000), 1.0);
  EXPECT_THROW(MultiStepLR(sgd, {5, 2}), Error);
}

TEST(LRScheduler, StateRestoresEpochAndLr) {
  Tensor p = Tensor::zeros({2}).set_requires_grad();
  SGD a({p}, {.lr = 1.0});
  StepLR s1(a, 3, 0.1);
  lrs(s1, a, 4);
  SavedState saved = s1.state();
  EXPECT_EQ(saved.counters[0], (std::pair<std::string, int64_t>{"last_epoch", 4}));
  // Resuming: a fresh optimiser (its lr from the config) and scheduler, then the saved epoch.
  SGD b({p}, {.lr = 1.0});
  StepLR s2(b, 3, 0.1);
  s2.load_state(saved);
  EXPECT_EQ(s2.last_epoch(), 4);
  EXPECT_NEAR(b.lr(), 0.1, 1e-15);
  expect_near(lrs(s2, b, 3), {0.1, 0.01, 0.01}, 1e-15);
  SavedState bad;
  bad.counters.emplace_back("epoch", 2);
  EXPECT_THROW(s2.load_state(bad), Error);
}

}  // namespace
}  // namespace hf
