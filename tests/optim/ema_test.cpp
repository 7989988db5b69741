#include <gtest/gtest.h>

#include <cmath>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/optim/ema.h"

namespace hf {
namespace {

class Net : public Module {
 public:
  explicit Net(double init) {
    w = register_parameter("w", Tensor::full({3}, init, DType::f64));
    b = register_buffer("steps", Tensor::zeros({1}, DType::i64));
  }
  Tensor w, b;
};

TEST(EMA, StartsAsCopyFrozenAndInEval) {
  auto src = std::make_shared<Net>(2.0), avg = std::make_shared<Net>(-7.0);
  EMA ema(src, avg);
  EXPECT_EQ(avg->w.to_double_vector(), (std::vector<double>(3, 2.0)));
  EXPECT_FALSE(avg->w.requires_grad());
  EXPECT_FALSE(avg->is_training());
  EXPECT_TRUE(src->w.requires_grad());
  EXPECT_EQ(ema.module(), avg);
}

TEST(EMA, ConstantSourceClosedForm) {
  auto src = std::make_shared<Net>(2.0), avg = std::make_shared<Net>(0.0);
  EMA ema(src, avg);
  {
    NoGradGuard ng;
    src->w.fill_(5.0);
    src->b.fill_(9);
  }
  const double beta = 0.8;
  for (int k = 1; k <= 6; ++k) {
    ema.update(beta);
    // e_k = q + (e_0 - q) beta^k with e_0 = 2, q = 5.
    for (double v : avg->w.to_double_vector()) EXPECT_NEAR(v, 5.0 + (2.0 - 5.0) * std::pow(beta, k), 1e-12) << k;
  }
  EXPECT_EQ(avg->b.to_vector<int64_t>(), (std::vector<int64_t>{9}));  // buffers are copied
}

TEST(EMA, VaryingSourceClosedForm) {
  auto src = std::make_shared<Net>(1.0), avg = std::make_shared<Net>(0.0);
  EMA ema(src, avg);
  const double beta = 0.3;  // below 0.5: the other branch of lerp
  const std::vector<double> s{4.0, -1.0, 2.5};
  for (double v : s) {
    NoGradGuard ng;
    src->w.fill_(v);
    ema.update(beta);
  }
  // e_3 = beta^3 e_0 + (1 - beta) sum_i beta^(3 - i) s_i
  const double want = std::pow(beta, 3) * 1.0 + (1 - beta) * (beta * beta * s[0] + beta * s[1] + s[2]);
  for (double v : avg->w.to_double_vector()) EXPECT_NEAR(v, want, 1e-12);
  ema.update(1.0);
  for (double v : avg->w.to_double_vector()) EXPECT_NEAR(v, want, 1e-15);  // beta 1 keeps the average
  ema.update(0.0);
  EXPECT_EQ(avg->w.to_double_vector(), (std::vector<double>(3, 2.5)));  // beta 0 copies the source
}

TEST(EMA, BetaFromHalfLife) {
  // StyleGAN2: batch 32, ema_kimg 10 -> 0.5^(32 / 10000).
  EXPECT_NEAR(beta_from_half_life(32, 10000), 0.9977843871238888, 1e-15);
  EXPECT_DOUBLE_EQ(beta_from_half_life(10, 10), 0.5);
  // After half_life images the old average weighs one half.
  EXPECT_NEAR(std::pow(beta_from_half_life(4, 100), 25), 0.5, 1e-14);
  EXPECT_THROW(beta_from_half_life(0, 10), Error);
  EXPECT_THROW(beta_from_half_life(4, 0), Error);
}

TEST(EMA, MismatchedModulesAreErrors) {
  struct Other : Module {
    Other() { register_parameter("w", Tensor::zeros({4}, DType::f64)); register_buffer("steps", Tensor::zeros({1})); }
  };
  auto src = std::make_shared<Net>(1.0);
  EXPECT_THROW(EMA(src, std::make_shared<Other>()), Error);
  EXPECT_THROW(EMA(src, src), Error);
  EMA ok(src, std::make_shared<Net>(0.0));
  EXPECT_THROW(ok.update(1.5), Error);
}

}  // namespace
}  // namespace hf
