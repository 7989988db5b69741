// PCA through the Gram matrix (spec §1.2): idempotent projection, exact reconstruction with <= K samples, error
// falling with K, the mean reproduced, orthonormal components.
#include "datasets/prepare/pca.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/rng.h"
#include "tests/support/op_check.h"

namespace hf::data {
namespace {

// N samples in D dims with decaying variance along random directions plus a little noise.
Tensor samples(int64_t n, int64_t d, uint64_t seed) {
  Generator g(seed);
  Tensor base = Tensor::randn({20, d}, g);
  Tensor w = Tensor::randn({n, 20}, g);
  Tensor noise = Tensor::randn({n, d}, g);
  Tensor x = Tensor::empty({n, d});
  const float *b = base.data<float>(), *ww = w.data<float>(), *e = noise.data<float>();
  float* o = x.data<float>();
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = 0; j < d; ++j) {
      double v = 0.5 + 0.01 * e[i * d + j];
      for (int k = 0; k < 20; ++k) v += ww[i * 20 + k] * b[k * d + j] / (1.0 + k);
      o[i * d + j] = static_cast<float>(v);
    }
  return x;
}

double max_abs_diff(const Tensor& a, const Tensor& b) {
  auto x = a.to_vector<float>(), y = b.to_vector<float>();
  double m = 0;
  for (size_t i = 0; i < x.size(); ++i) m = std::max(m, std::fabs(static_cast<double>(x[i]) - y[i]));
  return m;
}

double sq_error(const Tensor& a, const Tensor& b) {
  auto x = a.to_vector<float>(), y = b.to_vector<float>();
  double s = 0;
  for (size_t i = 0; i < x.size(); ++i) s += (static_cast<double>(x[i]) - y[i]) * (static_cast<double>(x[i]) - y[i]);
  return s;
}

TEST(Pca, ProjectionIsIdempotent) {
  const Tensor x = samples(40, 300, 1);
  const PcaBasis b = fit_pca(x, 15);
  ASSERT_EQ(b.size(), 15);
  const Tensor p = pca_project(b, x);
  EXPECT_LT(max_abs_diff(pca_project(b, p), p), 1e-4);
  // Unseen samples too.
  const Tensor y = samples(5, 300, 2);
  const Tensor py = pca_project(b, y);
  EXPECT_LT(max_abs_diff(pca_project(b, py), py), 1e-4);
}

TEST(Pca, ExactWithAtMostKSamples) {
  for (int64_t n : {1, 2, 7, 15}) {
    const Tensor x = samples(n, 200, 10 + n);
    const PcaBasis b = fit_pca(x, 15);
    EXPECT_LE(b.size(), std::max<int64_t>(n - 1, 0)) << n;
    EXPECT_LT(max_abs_diff(pca_project(b, x), x), 1e-4) << n;
  }
}

TEST(Pca, MeanIsReproducedAndComponentsOrthonormal) {
  const Tensor x = samples(30, 150, 3);
  const PcaBasis b = fit_pca(x, 10);
  // The mean is the projection of itself and the reconstruction from zero coefficients.
  const Tensor mean_row = Tensor::from_vector<float>(b.mean.to_vector<float>(), {1, 150});
  EXPECT_LT(max_abs_diff(pca_project(b, mean_row), mean_row), 1e-5);
  EXPECT_LT(max_abs_diff(pca_reconstruct(b, Tensor::zeros({1, b.size()})), mean_row), 1e-7);
  // The sample mean, computed directly.
  auto xv = x.to_vector<float>();
  auto mv = b.mean.to_vector<float>();
  for (int64_t j = 0; j < 150; ++j) {
    double m = 0;
    for (int64_t i = 0; i < 30; ++i) m += xv[i * 150 + j];
    EXPECT_NEAR(mv[j], m / 30, 1e-5);
  }
  auto u = b.components.to_vector<float>();
  for (int64_t a = 0; a < b.size(); ++a)
    for (int64_t c = 0; c < b.size(); ++c) {
      double d = 0;
      for (int64_t j = 0; j < 150; ++j) d += static_cast<double>(u[a * 150 + j]) * u[c * 150 + j];
      EXPECT_NEAR(d, a == c ? 1.0 : 0.0, 1e-4);
    }
  for (size_t k = 1; k < b.variances.size(); ++k) EXPECT_GE(b.variances[k - 1], b.variances[k]);
  // Coefficients then reconstruction is the projection.
  EXPECT_LT(max_abs_diff(pca_reconstruct(b, pca_coefficients(b, x)), pca_project(b, x)), 1e-5);
}

TEST(Pca, ErrorFallsWithMoreComponents) {
  const Tensor x = samples(50, 200, 4);
  double last = 1e300;
  for (int64_t k : {1, 2, 4, 8, 15, 30}) {
    const double e = sq_error(pca_project(fit_pca(x, k), x), x);
    EXPECT_LT(e, last) << k;
    last = e;
  }
}

TEST(Pca, RefusesBadInput) {
  test::expect_error([] { fit_pca(Tensor::zeros({3}), 2); }, {"fit_pca", "[N, D]"});
  test::expect_error([] { fit_pca(Tensor::zeros({3, 4}), 0); }, {"fit_pca", ">= 1"});
  const PcaBasis b = fit_pca(samples(5, 10, 5), 3);
  test::expect_error([&] { pca_project(b, Tensor::zeros({2, 11})); }, {"pca_project", "11 values", "dimension 10"});
}

}  // namespace
}  // namespace hf::data
