// The tables' bootstrap intervals (eval/bootstrap.h): percentile intervals of a statistic on resamples.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "eval/bootstrap.h"
#include "framework/core/rng.h"

namespace hf::eval {
namespace {

TEST(Bootstrap, ConstantValuesGiveAPointInterval) {
  const BootstrapInterval b = bootstrap_mean(std::vector<double>(20, 3.5), 100, 1);
  EXPECT_DOUBLE_EQ(b.estimate, 3.5);
  EXPECT_DOUBLE_EQ(b.low, 3.5);
  EXPECT_DOUBLE_EQ(b.high, 3.5);
  EXPECT_EQ(b.samples, 100);
}

// The mean of n standard normals: the 95 % interval's width is about 2 * 1.96 / sqrt(n), it holds the estimate, and
// it is reproducible for a seed.
TEST(Bootstrap, MeanIntervalHasTheNormalWidth) {
  Generator g(7);
  std::vector<double> v(400);
  for (double& x : v) x = g.normal();
  const BootstrapInterval b = bootstrap_mean(v, 2000, 3);
  EXPECT_NEAR(b.estimate, std::accumulate(v.begin(), v.end(), 0.0) / 400.0, 1e-12);
  EXPECT_LT(b.low, b.estimate);
  EXPECT_GT(b.high, b.estimate);
  EXPECT_NEAR(b.high - b.low, 2 * 1.96 / std::sqrt(400.0), 0.02);
  const BootstrapInterval again = bootstrap_mean(v, 2000, 3);
  EXPECT_EQ(again.low, b.low);
  EXPECT_EQ(again.high, b.high);
}

TEST(Bootstrap, TwoSamplesAreResampledApart) {
  // The difference of two means: sample 0 is constant, so all the spread comes from sample 1.
  const std::vector<double> a(10, 1.0), b{0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  const BootstrapInterval d = bootstrap(
      {10, 10},
      [&](const std::vector<std::vector<int64_t>>& idx) {
        double sa = 0, sb = 0;
        for (int64_t i : idx[0]) sa += a[static_cast<size_t>(i)];
        for (int64_t i : idx[1]) sb += b[static_cast<size_t>(i)];
        return sb / 10.0 - sa / 10.0;
      },
      500, 5);
  EXPECT_DOUBLE_EQ(d.estimate, 3.5);
  EXPECT_LT(d.low, 3.5);
  EXPECT_GT(d.high, 3.5);
  EXPECT_GE(d.low, -1.0);
  EXPECT_LE(d.high, 8.0);
  const BootstrapInterval s = bootstrap_std(b, 200, 1);
  EXPECT_NEAR(s.estimate, std::sqrt(8.25), 1e-12);  // ddof 0
}

TEST(Bootstrap, BadArgumentsAreErrors) {
  EXPECT_THROW(bootstrap_mean({}, 10, 1), std::exception);
  EXPECT_THROW(bootstrap_mean({1.0}, 0, 1), std::exception);
  EXPECT_THROW(bootstrap_mean({1.0}, 10, 1, 1.5), std::exception);
}

}  // namespace
}  // namespace hf::eval
