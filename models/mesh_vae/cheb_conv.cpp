// ChebConv: the fused Chebyshev basis (one pass over the recurrence), then the K products (spec §2.1).
#include "models/mesh_vae/cheb_conv.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include <Eigen/Core>

#include "framework/core/error.h"
#include "framework/core/threads.h"
#include "framework/nn/init.h"
#include "framework/nn/module_list.h"
#include "framework/autograd/grad_mode.h"
#include "framework/autograd/node.h"
#include "framework/ops/arith.h"
#include "framework/ops/concat.h"
#include "framework/ops/matmul.h"
#include "framework/ops/reduce.h"
#include "framework/ops/shape.h"

namespace hf::mesh_vae {

namespace {

template <typename T>
using RowMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using ColMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;

// sum_k T_k W_k^T for the basis t [(B,) V, K, in] and W_k [out, in]. The forward computes, in one parallel pass, the
// bits that the unfused layer got from K calls of linear() and K - 1 additions (matmul's blocks of 128 rows of one
// batch element, the same Eigen products, summed in k order), so checkpoints generate the meshes they always did;
// the backward is two GEMMs over all K terms, written with differentiable ops (second derivatives).
Tensor sum_of_terms(const Tensor& t, const std::vector<Tensor>& w) {
  const int64_t K = static_cast<int64_t>(w.size()), in = t.size(-1), out = w[0].size(0);
  const int64_t batch = t.dim() == 4 ? t.size(0) : 1, n = t.size(-3);
  Shape out_shape = t.shape();
  out_shape.pop_back();
  out_shape.back() = out;
  HF_CHECK(t.is_contiguous(), "ChebConv: the Chebyshev basis must be contiguous, got ", t.describe());
  Tensor y = Tensor::empty(out_shape, t.dtype());
  dispatch_float(t.dtype(), "ChebConv", [&]<typename T>() {
    std::vector<Tensor> wc;
    for (const Tensor& wk : w) wc.push_back(wk.is_contiguous() ? wk : wk.contiguous_copy());
    const T* tp = t.data<T>();
    T* yp = y.data<T>();
    constexpr int64_t kRows = 128;  // framework/ops/matmul.cpp's blocks
    const int64_t blocks = (n + kRows - 1) / kRows;
    parallel_for(batch * blocks, [&](int64_t u) {
      const int64_t b = u / blocks, r0 = (u % blocks) * kRows, rows = std::min(n, r0 + kRows) - r0;
      Eigen::Map<RowMat<T>> o(yp + (b * n + r0) * out, rows, out);
      std::vector<T> buffer(static_cast<size_t>(rows * out));
      Eigen::Map<RowMat<T>> term(buffer.data(), rows, out);
      for (int64_t k = 0; k < K; ++k) {
        Eigen::Map<const RowMat<T>, 0, Eigen::OuterStride<>> a(tp + (b * n + r0) * K * in + k * in, rows, in,
                                                                 Eigen::OuterStride<>(K * in));
        Eigen::Map<RowMat<T>>& dst = k == 0 ? o : term;
        const T* wk = wc[static_cast<size_t>(k)].data<T>();  // W_k^T [in, out]: element (i, j) at j * in + i
        if (in == 1 || out == 1)  // the map matmul picks for these strides
          dst.noalias() = a * Eigen::Map<const RowMat<T>, 0, Eigen::OuterStride<>>(wk, in, out, Eigen::OuterStride<>(1));
        else
          dst.noalias() = a * Eigen::Map<const ColMat<T>, 0, Eigen::OuterStride<>>(wk, in, out, Eigen::OuterStride<>(in));
        if (k > 0) o += term;
      }
    }, batch * n * out * in * K >= (1 << 16));
  });
  Tensors inputs{t};
  inputs.insert(inputs.end(), w.begin(), w.end());
  return record("chebyshev_terms", inputs, y, inputs, [K](const BackwardContext& c) {
    const Tensor ts = c.saved(0);
    Tensors w_k;
    for (int64_t k = 0; k < K; ++k) w_k.push_back(c.saved(static_cast<size_t>(1 + k)));
    const int64_t in = w_k[0].size(1);
    Tensors grads(static_cast<size_t>(1 + K));
    Shape flat = ts.shape();
    flat.pop_back();
    flat.back() = K * in;  // [(B,) V, K in]
    if (c.needs_input_grad(0)) grads[0] = reshape(matmul(c.grad(), concat(w_k, 1)), ts.shape());
    bool any_w = false;
    for (int64_t k = 0; k < K; ++k) any_w = any_w || c.needs_input_grad(static_cast<size_t>(1 + k));
    if (any_w) {
      // [(B,) K in, V] @ [(B,) V, out], summed over the batch: [K in, out]; W_k's gradient is its rows, transposed.
      Tensor gw = matmul(transpose(reshape(ts, flat), -1, -2), c.grad());
      if (gw.dim() == 3) gw = sum(gw, {0});
      for (int64_t k = 0; k < K; ++k)
        if (c.needs_input_grad(static_cast<size_t>(1 + k)))
          grads[static_cast<size_t>(1 + k)] = transpose(slice(gw, 0, k * in, (k + 1) * in), 0, 1);
    }
    return grads;
  });
}

}  // namespace

ChebConv::ChebConv(SparseMatrixPtr L, int64_t in, int64_t out, int64_t k, Generator& gen, DType dtype)
    : in_channels(in), out_channels(out), K(k), laplacian(std::move(L)) {
  HF_CHECK(laplacian != nullptr, "ChebConv: the Laplacian is null");
  HF_CHECK(laplacian->rows() == laplacian->cols(), "ChebConv: the Laplacian must be square, got ",
           laplacian->rows(), " x ", laplacian->cols());
  HF_CHECK(in > 0 && out > 0, "ChebConv: in_channels and out_channels must be positive, got ", in, " and ", out);
  HF_CHECK(k >= 1, "ChebConv: K (the number of Chebyshev terms) must be >= 1, got ", k);
  // PyTorch Geometric's dotted names `lins.<k>.weight`: bias-free linear maps holding only their weight.
  auto lins = register_module("lins", std::make_shared<ModuleList<>>());
  for (int64_t i = 0; i < k; ++i) {
    Tensor w = Tensor::empty({out, in}, dtype);
    init::xavier_uniform_(w, gen);
    weights.push_back(lins->append(std::make_shared<Module>())->register_parameter("weight", w));
  }
  bias = register_parameter("bias", Tensor::zeros({out}, dtype));
}

Tensor ChebConv::forward(const Tensor& x) const {
  HF_CHECK(x.defined(), describe(), ": undefined input");
  HF_CHECK((x.dim() == 2 || x.dim() == 3) && x.size(-1) == in_channels && x.size(-2) == laplacian->rows(),
           describe(), ": input ", x.describe(), " must be [V, ", in_channels, "] or [B, V, ", in_channels,
           "] with V = ", laplacian->rows());
  if (K == 1) return linear(x, weights[0], bias);
  return sum_of_terms(chebyshev_basis(laplacian, x, K), weights) + bias;
}

std::string ChebConv::describe() const {
  std::ostringstream s;
  s << "ChebConv(" << in_channels << " -> " << out_channels << ", K=" << K << ", V=" << laplacian->rows() << ")";
  return s.str();
}

}  // namespace hf::mesh_vae
