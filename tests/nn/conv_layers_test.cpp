// The conv-family layers of framework/nn: torch's state-dict names and default init bounds, shapes, batch norm's
// running statistics and eval mode, instance norm, and bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/error.h"
#include "framework/nn/batch_norm2d.h"
#include "framework/nn/conv2d.h"
#include "framework/nn/conv_transpose2d.h"
#include "framework/nn/instance_norm2d.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

std::vector<std::string> names_of(const Module& m) {
  std::vector<std::string> out;
  for (const auto& [n, t] : m.state_dict()) out.push_back(n);
  return out;
}

double max_abs(const Tensor& t) {
  double m = 0;
  for (double v : t.to_double_vector()) m = std::max(m, std::abs(v));
  return m;
}

TEST(Conv2dLayer, NamesShapesAndTorchInit) {
  Generator gen(3);
  Conv2d c(4, 8, 4, {.stride = 2, .padding = 1}, gen);
  EXPECT_EQ(names_of(c), (std::vector<std::string>{"weight", "bias"}));
  EXPECT_EQ(c.weight.shape(), (Shape{8, 4, 4, 4}));
  const double bound = 1.0 / std::sqrt(64.0);  // kaiming_uniform(a = sqrt 5) and the bias rule: 1/sqrt(fan_in)
  EXPECT_LE(max_abs(c.weight), bound);
  EXPECT_GT(max_abs(c.weight), 0.9 * bound);
  EXPECT_LE(max_abs(c.bias), bound);
  EXPECT_EQ(c(Tensor::zeros({2, 4, 16, 16})).shape(), (Shape{2, 8, 8, 8}));
  test::expect_error([&] { c(Tensor::zeros({2, 3, 16, 16})); }, {"Conv2d(4 -> 8", "[*, 4, *, *]"});
  Conv2d sn(4, 8, 3, {.stride = 1, .padding = 1, .bias = false, .spectral_norm = true}, gen);
  EXPECT_EQ(names_of(sn), (std::vector<std::string>{"weight_orig", "weight_u", "weight_v"}));
  EXPECT_EQ(sn.sn->u.shape(), (Shape{8}));
  EXPECT_EQ(sn.sn->v.shape(), (Shape{36}));
  EXPECT_THROW(Conv2d(0, 8, 3, {}, gen), Error);
}

TEST(ConvTranspose2dLayer, NamesShapesAndTorchInit) {
  Generator gen(4);
  ConvTranspose2d t(8, 3, 4, 2, 1, true, gen);
  EXPECT_EQ(names_of(t), (std::vector<std::string>{"weight", "bias"}));
  EXPECT_EQ(t.weight.shape(), (Shape{8, 3, 4, 4}));
  const double bound = 1.0 / std::sqrt(48.0);  // torch's fan_in of a transposed conv is size(1) k k
  EXPECT_LE(max_abs(t.weight), bound);
  EXPECT_GT(max_abs(t.weight), 0.8 * bound);
  EXPECT_EQ(t(Tensor::zeros({1, 8, 5, 7})).shape(), (Shape{1, 3, 10, 14}));
  ConvTranspose2d nb(8, 3, 4, 2, 1, false, gen);
  EXPECT_EQ(names_of(nb), (std::vector<std::string>{"weight"}));
}

TEST(BatchNorm2dLayer, RunningStatisticsAndEvalMode) {
  BatchNorm2d bn(2);
  EXPECT_EQ(names_of(bn),
            (std::vector<std::string>{"weight", "bias", "running_mean", "running_var", "num_batches_tracked"}));
  // Channel 0 holds 1, 3 (mean 2, unbiased var 2); channel 1 holds 0, 0.
  const Tensor x = Tensor::from_values({1, 0, 3, 0}, {2, 2, 1, 1});
  const Tensor y = bn(x);
  test::expect_near(y.to_double_vector(), {-1, 0, 1, 0}, 1e-4);
  test::expect_near(bn.running_mean.to_double_vector(), {0.2, 0}, 1e-6);
  test::expect_near(bn.running_var.to_double_vector(), {0.9 + 0.1 * 2, 0.9}, 1e-6);
  EXPECT_EQ(bn.num_batches_tracked.item(), 1);
  bn.eval();
  const Tensor e = bn(Tensor::from_values({0.2, 0}, {1, 2, 1, 1}));
  test::expect_near(e.to_double_vector(), {0, 0}, 1e-6);  // normalised by the running statistics
  EXPECT_EQ(bn.num_batches_tracked.item(), 1);
  bn.train();
  test::expect_error([&] { bn(Tensor::zeros({1, 2, 1, 1})); }, "one value per channel");
}

TEST(InstanceNorm2dLayer, NormalisesEachPlane) {
  InstanceNorm2d in(2);
  EXPECT_TRUE(in.state_dict().empty());
  Generator gen(5);
  const Tensor y = in(Tensor::randn({2, 2, 4, 4}, gen) * 3.0 + 1.0);
  const Tensor m = mean(y, {2, 3});
  for (double v : m.to_double_vector()) EXPECT_NEAR(v, 0.0, 1e-5);
  test::expect_error([&] { in(Tensor::zeros({1, 2, 1, 1})); }, "one pixel per plane");
}

}  // namespace
}  // namespace hf
