#include <gtest/gtest.h>

#include <cmath>

#include "framework/ops/dropout.h"
#include "framework/ops/ops.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;

TEST(Dropout, IdentityWhenEvaluatingOrPZero) {
  Generator g(1);
  Tensor x = test::uniform64({2, 3}, 1);
  Generator::State before = g.state();
  EXPECT_EQ(dropout(x, 0.5, false, g).to_vector<double>(), x.to_vector<double>());
  EXPECT_EQ(dropout(x, 0.0, true, g).to_vector<double>(), x.to_vector<double>());
  EXPECT_EQ(g.state().state, before.state);  // nothing drawn
}

TEST(Dropout, MaskMatchesSequentialDraws) {
  const double p = 0.3;
  Tensor x = test::uniform64({4, 5}, 2, 0.5, 1.5, false);
  Generator g(42, 1), ref(42, 1);
  std::vector<double> y = dropout(x, p, true, g).to_vector<double>();
  std::vector<double> xv = x.to_vector<double>();
  for (size_t i = 0; i < y.size(); ++i) {
    const bool keep = ref.uniform() >= p;
    EXPECT_DOUBLE_EQ(y[i], keep ? xv[i] / (1 - p) : 0.0) << "at " << i;
  }
  EXPECT_EQ(g.state().state, ref.state().state);
}

TEST(Dropout, KeepFractionAndDeterminism) {
  Tensor x = Tensor::ones({4000});
  Generator g1(7), g2(7);
  std::vector<float> a = dropout(x, 0.25, true, g1).to_vector<float>();
  std::vector<float> b = dropout(x, 0.25, true, g2).to_vector<float>();
  EXPECT_EQ(a, b);
  int kept = 0;
  for (float v : a) {
    EXPECT_TRUE(v == 0.0f || std::abs(v - 1.0f / 0.75f) < 1e-6f) << v;
    kept += v != 0.0f;
  }
  EXPECT_NEAR(kept / 4000.0, 0.75, 0.03);
  std::vector<float> c = dropout(x, 0.25, true, g1).to_vector<float>();
  EXPECT_NE(a, c);  // the generator moved on
}

TEST(Dropout, GradientIsScaledMask) {
  const double p = 0.4;
  Tensor x = test::uniform64({3, 4}, 3, 0.5, 1.5);
  Generator g(9);
  Tensor y = dropout(x, p, true, g);
  sum(y).backward();
  std::vector<double> gx = x.grad().to_vector<double>(), yv = y.to_vector<double>(), xv = x.to_vector<double>();
  for (size_t i = 0; i < gx.size(); ++i) EXPECT_DOUBLE_EQ(gx[i], yv[i] == 0.0 ? 0.0 : 1.0 / (1 - p));
  // A fresh generator per call keeps f deterministic for the finite differences.
  test::expect_gradients("dropout", [p](const Tensors& t) {
    Generator gen(5);
    return Tensors{dropout(t[0], p, true, gen) * t[0]};
  }, {test::uniform64({2, 5}, 4)});
}

TEST(Dropout, Errors) {
  Generator g(1);
  Tensor x = Tensor::ones({2, 2});
  expect_error([&] { dropout(x, 1.0, true, g); }, {"dropout", "[0, 1)", "float32[2,2]"});
  expect_error([&] { dropout(x, -0.1, true, g); }, {"dropout"});
  expect_error([&] { dropout(x, std::nan(""), true, g); }, {"dropout"});
  expect_error([&] { dropout(Tensor::zeros({3}, DType::i64), 0.5, true, g); }, {"dropout", "int64"});
}

}  // namespace
}  // namespace hf
