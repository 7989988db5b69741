// Spectral norm (framework/nn/spectral_norm.h): the power iteration converges, so sigma(W / sigma) -> 1 (spec §4.5);
// eval mode leaves u and v alone; the normalised weight's first and second gradients (u, v fixed, as torch).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "framework/nn/conv2d.h"
#include "framework/nn/spectral_norm.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

double largest_singular_value(const Tensor& w) {
  const std::vector<double> v = w.to_double_vector();
  const int64_t rows = w.size(0), cols = w.numel() / rows;
  Eigen::MatrixXd m(rows, cols);
  for (int64_t r = 0; r < rows; ++r)
    for (int64_t c = 0; c < cols; ++c) m(r, c) = v[static_cast<size_t>(r * cols + c)];
  return Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues()(0);
}

TEST(SpectralNorm, PowerIterationConvergesToUnitSpectralNorm) {
  Generator gen(11);
  Conv2d c(6, 8, 3, {.stride = 1, .padding = 1, .bias = false, .spectral_norm = true}, gen);
  const double true_sigma = largest_singular_value(c.weight);
  const Tensor x = Tensor::zeros({1, 6, 4, 4});
  for (int i = 0; i < 20; ++i) c(x);  // one power iteration per training forward
  EXPECT_NEAR(c.sn->sigma(c.weight), true_sigma, 1e-3 * true_sigma);
  EXPECT_NEAR(largest_singular_value(c.effective_weight()), 1.0, 1e-3);
  // Eval mode uses u and v as stored.
  const std::vector<double> u = c.sn->u.to_double_vector();
  c.eval();
  c(x);
  EXPECT_EQ(c.sn->u.to_double_vector(), u);
}

TEST(SpectralNorm, FirstAndSecondGradients) {
  Module holder;
  Generator gen(12);
  const Tensor w0 = test::uniform64({3, 2, 2, 2}, 13);
  SpectralNorm sn(holder, "weight", w0, gen);
  test::expect_gradients(
      "spectral_norm", [&](const Tensors& in) { return Tensors{sn.normalise(in[0], /*training=*/false)}; }, {w0});
}

}  // namespace
}  // namespace hf
