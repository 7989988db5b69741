// ChebConv (spec §2.1): K = 1 is a per-vertex linear map, the recurrence matches a dense reference, and the
// first and second gradients in x, the weights and the bias match central differences.
#include "models/mesh_vae/cheb_conv.h"

#include <gtest/gtest.h>

#include "framework/nn/init.h"
#include "framework/ops/ops.h"
#include "tests/support/grid_head.h"
#include "tests/support/op_check.h"

namespace hf::mesh_vae {
namespace {

SparseMatrixPtr small_laplacian(int64_t nx, int64_t ny) {
  return test::grid_hierarchy(nx, ny, 0).laplacians[0];
}

TEST(ChebConv, NamesFollowPyTorchGeometric) {
  Generator g(1, 2);
  ChebConv conv(small_laplacian(3, 3), 2, 4, 3, g);
  std::vector<std::string> names;
  for (const auto& [n, t] : conv.named_parameters()) names.push_back(n + ":" + t.describe());
  // torch's order: the module's own parameter, then its children's.
  EXPECT_EQ(names, (std::vector<std::string>{"bias:float32[4]", "lins.0.weight:float32[4,2]",
                                             "lins.1.weight:float32[4,2]", "lins.2.weight:float32[4,2]"}));
  for (float b : conv.bias.to_vector<float>()) EXPECT_EQ(b, 0.f);
  // Xavier-uniform bound sqrt(6 / (2 + 4)) = 1.
  for (float w : conv.weights[1].to_vector<float>()) EXPECT_LE(std::abs(w), 1.f);
}

TEST(ChebConv, KOneIsPerVertexLinear) {
  Generator g(3, 1);
  ChebConv conv(small_laplacian(4, 3), 3, 5, 1, g, DType::f64);
  Generator b(9, 1);
  init::uniform_(conv.bias, b, -1, 1);
  const Tensor x = test::uniform64({2, 12, 3}, 7, -1, 1, false);
  const Tensor y = conv(x);
  const Tensor want = linear(x, conv.weights[0], conv.bias);
  test::expect_values(y, want.to_vector<double>(), 1e-12);
}

TEST(ChebConv, MatchesDenseRecurrence) {
  const int64_t V = 12, Fi = 2, Fo = 3, K = 4;
  SparseMatrixPtr L = small_laplacian(4, 3);
  Generator g(5, 1);
  ChebConv conv(L, Fi, Fo, K, g, DType::f64);
  Generator b(10, 1);
  init::uniform_(conv.bias, b, -1, 1);
  const Tensor x = test::uniform64({V, Fi}, 8, -1, 1, false);
  const std::vector<double> Ld = L->to_dense(DType::f64).to_vector<double>();
  const std::vector<double> xv = x.to_vector<double>();
  // Dense T_k (V x Fi) by the recurrence, then y = sum_k T_k W_k^T + b.
  std::vector<std::vector<double>> T(K, std::vector<double>(V * Fi, 0.0));
  T[0] = xv;
  auto apply = [&](const std::vector<double>& a) {
    std::vector<double> r(V * Fi, 0.0);
    for (int64_t i = 0; i < V; ++i)
      for (int64_t j = 0; j < V; ++j)
        for (int64_t f = 0; f < Fi; ++f) r[i * Fi + f] += Ld[i * V + j] * a[j * Fi + f];
    return r;
  };
  T[1] = apply(xv);
  for (int64_t k = 2; k < K; ++k) {
    const auto LT = apply(T[k - 1]);
    for (int64_t i = 0; i < V * Fi; ++i) T[k][i] = 2 * LT[i] - T[k - 2][i];
  }
  std::vector<double> want(V * Fo);
  const auto bias = conv.bias.to_vector<double>();
  for (int64_t i = 0; i < V; ++i)
    for (int64_t o = 0; o < Fo; ++o) {
      double s = bias[o];
      for (int64_t k = 0; k < K; ++k) {
        const auto w = conv.weights[k].to_vector<double>();
        for (int64_t f = 0; f < Fi; ++f) s += T[k][i * Fi + f] * w[o * Fi + f];
      }
      want[i * Fo + o] = s;
    }
  test::expect_values(conv(x), want, 1e-12);
  // Batched input gives each batch element's result.
  const Tensor xb = stack({x, x * 2.0}, 0);
  const Tensor yb = conv(xb);
  test::expect_values(select(yb, 0, 0), want, 1e-12);
}

TEST(ChebConv, GradientsAndSecondGradients) {
  Generator g(11, 1);
  ChebConv conv(small_laplacian(3, 3), 2, 2, 3, g, DType::f64);
  const Tensors inputs{test::uniform64({2, 9, 2}, 1), test::uniform64({2, 2}, 2), test::uniform64({2, 2}, 3),
                       test::uniform64({2, 2}, 4), test::uniform64({2}, 5)};
  test::expect_gradients(
      "ChebConv",
      [&](const Tensors& in) {
        ChebConv& c = conv;
        const std::vector<Tensor> saved = c.weights;
        const Tensor saved_bias = c.bias;
        c.weights = {in[1], in[2], in[3]};
        c.bias = in[4];
        // A smooth nonlinearity after the layer so the second derivatives are not all zero.
        Tensors out{tanh(c(in[0]))};
        c.weights = saved;
        c.bias = saved_bias;
        return out;
      },
      inputs);
}

TEST(ChebConv, ForwardKeepsTheUnfusedBits) {
  // The fused layer must give checkpoints the outputs they always had (GeometryOldCheckpoint compares meshes bit for
  // bit): the unfused recurrence, one spmm and one linear a hop, float32, batched and not, widths 1, 3 and 16.
  for (const auto& [in, out] : std::vector<std::pair<int64_t, int64_t>>{{3, 16}, {16, 3}, {1, 4}, {4, 1}}) {
    Generator g(12, 1);
    ChebConv conv(small_laplacian(15, 13), in, out, 6, g);
    Generator b(13, 1);
    init::uniform_(conv.bias, b, -1, 1);
    const Tensor x = to_dtype(test::uniform64({3, 195, in}, 14, -1, 1, false), DType::f32);
    for (const Tensor& xi : {x, select(x, 0, 1)}) {
      Tensor t_prev = xi, t_cur = spmm(conv.laplacian, xi);
      Tensor y = linear(xi, conv.weights[0]) + linear(t_cur, conv.weights[1]);
      for (size_t k = 2; k < 6; ++k) {
        Tensor t_next = 2.0 * spmm(conv.laplacian, t_cur) - t_prev;
        y = y + linear(t_next, conv.weights[k]);
        t_prev = t_cur;
        t_cur = t_next;
      }
      EXPECT_EQ(conv(xi).to_vector<float>(), (y + conv.bias).to_vector<float>()) << in << " -> " << out;
    }
  }
}

TEST(ChebConv, RejectsBadShapes) {
  Generator g(1, 1);
  test::expect_error([&] { ChebConv bad(small_laplacian(3, 3), 2, 2, 0, g); }, {"K", ">= 1"});
  ChebConv conv(small_laplacian(3, 3), 2, 2, 2, g);
  test::expect_error([&] { conv(Tensor::zeros({8, 2})); }, {"ChebConv(2 -> 2, K=2, V=9)", "[V, 2]", "V = 9"});
}

}  // namespace
}  // namespace hf::mesh_vae
