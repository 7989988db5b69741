// Constant sparse matrices (CSR) and their product with dense tensors: graph Laplacians and mesh
// up/down-sampling matrices. The matrix is data, not a parameter: it never receives a gradient.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "framework/core/tensor.h"

namespace hf {

class SparseMatrix;
using SparseMatrixPtr = std::shared_ptr<const SparseMatrix>;

// Immutable; the transpose is built with the matrix and shared, so transpose() is free.
class SparseMatrix {
 public:
  // Entries (r[k], c[k], v[k]); duplicates are summed. Throws hf::Error on a bad size or index.
  static SparseMatrixPtr from_triplets(int64_t rows, int64_t cols, const std::vector<int64_t>& r,
                                       const std::vector<int64_t>& c, const std::vector<double>& v);

  int64_t rows() const;
  int64_t cols() const;
  int64_t nnz() const;  // stored entries after duplicates were summed
  SparseMatrixPtr transpose() const;
  Tensor to_dense(DType dtype = DType::f32) const;  // [rows, cols]
  // The stored entries (float64), row by row and by increasing column within a row: what from_triplets rebuilds.
  struct Triplets {
    std::vector<int64_t> rows, cols;
    std::vector<double> values;
  };
  Triplets to_triplets() const;

  struct Data;  // both orientations in both float types (defined in sparse.cpp)
  SparseMatrix(std::shared_ptr<const Data> data, bool transposed) : data_(std::move(data)), transposed_(transposed) {}
  const Data& data() const { return *data_; }
  bool transposed() const { return transposed_; }

 private:
  std::shared_ptr<const Data> data_;
  bool transposed_;
};

// A x for x of shape [m], [m, f] or [batch, m, f] (A: [n, m]) -> [n], [n, f] or [batch, n, f];
// float32 or float64. Each output row sums its entries in a fixed order (deterministic).
// Differentiable in x (gradient A^T g); A is constant.
Tensor spmm(const SparseMatrixPtr& A, const Tensor& x);

// The Chebyshev basis of ChebConv in one pass: x [V, C] or [B, V, C] (A: [V, V]) -> [V, K, C] or [B, V, K, C] with
// T_0 = x, T_1 = A x, T_k = 2 A T_{k-1} - T_{k-2}, channels innermost, so ChebConv's K products are one GEMM over
// K C columns. Each hop sums a row's entries in storage order, as spmm does (deterministic for any thread count).
// Differentiable (twice) in x: the gradient is chebyshev_adjoint(A^T, g).
Tensor chebyshev_basis(const SparseMatrixPtr& A, const Tensor& x, int64_t K);
// sum_k T_k(M) g_k for g [V, K, C] or [B, V, K, C] (M: [V, V]) -> [V, C] or [B, V, C], by Clenshaw's recurrence
// b_k = g_k + 2 M b_{k+1} - b_{k+2}: the transpose of chebyshev_basis(M^T, ., K). Differentiable (twice) in g.
Tensor chebyshev_adjoint(const SparseMatrixPtr& M, const Tensor& g);

}  // namespace hf
