#include <gtest/gtest.h>

#include "framework/core/threads.h"
#include "framework/ops/ops.h"
#include "framework/ops/sparse.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;

// 3x4 with a duplicate at (0, 1) (2 + 3) and an empty row 1.
SparseMatrixPtr small_matrix() {
  return SparseMatrix::from_triplets(3, 4, {0, 0, 2, 0, 2, 2}, {1, 3, 0, 1, 2, 3}, {2, -1, 4, 3, 0.5, -2});
}

// A random n x m matrix with about `per_row` entries per row (some duplicated).
SparseMatrixPtr random_matrix(int64_t n, int64_t m, int per_row, uint64_t seed) {
  Generator g(seed, 3);
  std::vector<int64_t> r, c;
  std::vector<double> v;
  for (int64_t i = 0; i < n; ++i)
    for (int k = 0; k < per_row; ++k) {
      r.push_back(i);
      c.push_back(static_cast<int64_t>(g.below(static_cast<uint64_t>(m))));
      v.push_back(g.uniform() * 2 - 1);
    }
  return SparseMatrix::from_triplets(n, m, r, c, v);
}

void expect_near_vectors(const std::vector<double>& a, const std::vector<double>& b, double tol) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], tol) << "at " << i;
}

TEST(Sparse, FromTripletsSumsDuplicates) {
  SparseMatrixPtr A = small_matrix();
  EXPECT_EQ(A->rows(), 3);
  EXPECT_EQ(A->cols(), 4);
  EXPECT_EQ(A->nnz(), 5);
  EXPECT_EQ(A->to_dense(DType::f64).to_vector<double>(),
            (std::vector<double>{0, 5, 0, -1, 0, 0, 0, 0, 4, 0, 0.5, -2}));
  Tensor d32 = A->to_dense(DType::f32);
  EXPECT_EQ(d32.dtype(), DType::f32);
  EXPECT_EQ(d32.shape(), (Shape{3, 4}));
}

TEST(Sparse, TransposeIsSharedAndCorrect) {
  SparseMatrixPtr A = small_matrix();
  SparseMatrixPtr At = A->transpose();
  EXPECT_EQ(At->rows(), 4);
  EXPECT_EQ(At->cols(), 3);
  EXPECT_EQ(At->nnz(), 5);
  EXPECT_EQ(At->to_dense(DType::f64).to_vector<double>(),
            transpose(A->to_dense(DType::f64), 0, 1).to_vector<double>());
  EXPECT_EQ(&At->data(), &A->data());  // the same stored matrices, no recomputation
  EXPECT_EQ(At->transpose()->to_dense(DType::f64).to_vector<double>(), A->to_dense(DType::f64).to_vector<double>());
}

TEST(Sparse, SpmmValues) {
  SparseMatrixPtr A = small_matrix();
  // Hand-computed: rows [0 5 0 -1], [0 0 0 0], [4 0 0.5 -2] times x = [1 2 3 4].
  Tensor x = Tensor::from_values({1, 2, 3, 4}, {4}, DType::f64);
  Tensor y = spmm(A, x);
  EXPECT_EQ(y.shape(), (Shape{3}));
  EXPECT_EQ(y.to_vector<double>(), (std::vector<double>{6, 0, -2.5}));
  for (DType dt : {DType::f32, DType::f64}) {
    Tensor dense = A->to_dense(dt);
    Tensor x2 = to_dtype(test::uniform64({4, 3}, 1, -1, 1, false), dt);
    Tensor x3 = to_dtype(test::uniform64({2, 4, 3}, 2, -1, 1, false), dt);
    Tensor y2 = spmm(A, x2), y3 = spmm(A, x3);
    EXPECT_EQ(y2.dtype(), dt);
    EXPECT_EQ(y2.shape(), (Shape{3, 3}));
    EXPECT_EQ(y3.shape(), (Shape{2, 3, 3}));
    const double tol = dt == DType::f32 ? 1e-5 : 1e-12;
    expect_near_vectors(y2.to_double_vector(), matmul(dense, x2).to_double_vector(), tol);
    expect_near_vectors(y3.to_double_vector(), matmul(dense, x3).to_double_vector(), tol);
  }
}

TEST(Sparse, SpmmNonContiguousInput) {
  SparseMatrixPtr A = small_matrix();
  Tensor x = transpose(test::uniform64({3, 4}, 5, -1, 1, false), 0, 1);  // [4, 3], column-major
  ASSERT_FALSE(x.is_contiguous());
  expect_near_vectors(spmm(A, x).to_double_vector(), matmul(A->to_dense(DType::f64), x).to_double_vector(), 1e-12);
}

TEST(Sparse, SpmmGradientIsTransposeProduct) {
  SparseMatrixPtr A = small_matrix();
  Tensor x = test::uniform64({4, 2}, 3);
  Tensor w = test::uniform64({3, 2}, 4, -1, 1, false);
  sum(spmm(A, x) * w).backward();
  expect_near_vectors(x.grad().to_vector<double>(),
                      matmul(transpose(A->to_dense(DType::f64), 0, 1), w).to_vector<double>(), 1e-12);
}

TEST(Sparse, SpmmGradients) {
  SparseMatrixPtr A = small_matrix();
  test::expect_gradients("spmm [m]", [A](const Tensors& t) { return Tensors{spmm(A, t[0])}; },
                         {test::uniform64({4}, 6)});
  test::expect_gradients("spmm [m, f]", [A](const Tensors& t) { return Tensors{spmm(A, t[0])}; },
                         {test::uniform64({4, 2}, 7)});
  test::expect_gradients("spmm [b, m, f]", [A](const Tensors& t) { return Tensors{spmm(A, t[0])}; },
                         {test::uniform64({2, 4, 2}, 8)});
  // Nonlinear in x, so the second derivative is not zero: x^T A^T A x style.
  SparseMatrixPtr S = SparseMatrix::from_triplets(3, 3, {0, 1, 2, 0, 2}, {0, 1, 2, 2, 0}, {2, -1, 1, 0.5, 0.5});
  test::expect_gradients("spmm squared", [S](const Tensors& t) {
    Tensor y = spmm(S, t[0]);
    return Tensors{y * spmm(S, y * t[0])};
  }, {test::uniform64({3, 2}, 9)});
}

TEST(Sparse, SpmmDeterministicAcrossThreads) {
  SparseMatrixPtr A = random_matrix(600, 500, 12, 11);
  Tensor x = to_dtype(test::uniform64({500, 16}, 12, -1, 1, false), DType::f32);
  const int saved = num_threads();
  set_num_threads(1);
  std::vector<float> one = spmm(A, x).to_vector<float>();
  set_num_threads(2);
  std::vector<float> two = spmm(A, x).to_vector<float>();
  std::vector<float> again = spmm(A, x).to_vector<float>();
  set_num_threads(saved);
  EXPECT_EQ(one, two);
  EXPECT_EQ(two, again);
}

// T_k(A) x by the dense recurrence, stacked as [B, V, K, C].
Tensor dense_chebyshev(const SparseMatrixPtr& A, const Tensor& x, int64_t K) {
  const Tensor d = A->to_dense(DType::f64);
  std::vector<Tensor> t{x, matmul(d, x)};
  for (int64_t k = 2; k < K; ++k) t.push_back(matmul(d, t[k - 1]) * 2.0 - t[k - 2]);
  t.resize(static_cast<size_t>(K));
  return stack(t, -2);
}

TEST(Sparse, ChebyshevBasisMatchesRecurrence) {
  SparseMatrixPtr A = random_matrix(9, 9, 3, 21);
  const Tensor x = test::uniform64({2, 9, 3}, 22, -1, 1, false);
  for (int64_t K : {1, 2, 5}) {
    const Tensor t = chebyshev_basis(A, x, K);
    EXPECT_EQ(t.shape(), (Shape{2, 9, K, 3}));
    expect_near_vectors(t.to_double_vector(), dense_chebyshev(A, x, K).to_double_vector(), 1e-12);
    // The adjoint is the transpose: <basis(A, x), g> = <x, adjoint(A^T, g)>.
    const Tensor g = test::uniform64({2, 9, K, 3}, 23, -1, 1, false);
    EXPECT_NEAR(sum(t * g).item(), sum(x * chebyshev_adjoint(A->transpose(), g)).item(), 1e-12);
  }
  const Tensor x2 = test::uniform64({9, 3}, 24, -1, 1, false);  // unbatched
  expect_near_vectors(chebyshev_basis(A, x2, 4).to_double_vector(), dense_chebyshev(A, x2, 4).to_double_vector(),
                      1e-12);
  EXPECT_EQ(chebyshev_adjoint(A, test::uniform64({9, 4, 3}, 25)).shape(), (Shape{9, 3}));
}

TEST(Sparse, ChebyshevGradients) {
  SparseMatrixPtr A = random_matrix(5, 5, 2, 26);
  // Linear in their inputs, so a product with the input gives nonzero second derivatives.
  test::expect_gradients("chebyshev_basis", [A](const Tensors& t) {
    return Tensors{chebyshev_basis(A, t[0], 4) * unsqueeze(t[0], -2)};
  }, {test::uniform64({2, 5, 2}, 27)});
  test::expect_gradients("chebyshev_adjoint", [A](const Tensors& t) {
    return Tensors{chebyshev_adjoint(A, t[0]) * select(t[0], -2, 1)};
  }, {test::uniform64({5, 3, 2}, 28)});
}

TEST(Sparse, ChebyshevDeterministicAcrossThreads) {
  SparseMatrixPtr A = random_matrix(700, 700, 6, 29);
  for (int64_t batch : {1, 3}) {  // hop by hop over rows, and one batch element a thread
    const Tensor x = to_dtype(test::uniform64({batch, 700, 16}, 30, -1, 1, false), DType::f32);
    const Tensor g = to_dtype(test::uniform64({batch, 700, 6, 16}, 31, -1, 1, false), DType::f32);
    test::expect_same_for_1_and_4_threads([&] {
      return std::make_pair(chebyshev_basis(A, x, 6).to_vector<float>(), chebyshev_adjoint(A, g).to_vector<float>());
    });
  }
}

TEST(Sparse, Errors) {
  expect_error([] { SparseMatrix::from_triplets(3, 4, {0, 3}, {0, 0}, {1, 1}); }, {"from_triplets", "(3, 0)", "3x4"});
  expect_error([] { SparseMatrix::from_triplets(3, 4, {0}, {-1}, {1}); }, {"from_triplets", "(0, -1)"});
  expect_error([] { SparseMatrix::from_triplets(3, 4, {0, 1}, {0}, {1, 1}); }, {"from_triplets"});
  expect_error([] { SparseMatrix::from_triplets(-1, 4, {}, {}, {}); }, {"from_triplets", "negative"});
  SparseMatrixPtr A = small_matrix();
  expect_error([&] { spmm(A, Tensor::zeros({5}, DType::f64)); }, {"spmm", "sparse[3,4]", "float64[5]"});
  expect_error([&] { spmm(A, Tensor::zeros({2, 3, 2})); }, {"spmm", "sparse[3,4]", "float32[2,3,2]"});
  expect_error([&] { spmm(A, Tensor::zeros({1, 2, 4, 2})); }, {"spmm", "float32[1,2,4,2]"});
  expect_error([&] { spmm(A, Tensor::scalar(1.0)); }, {"spmm", "float32[]"});
  expect_error([&] { spmm(A, Tensor::zeros({4}, DType::i64)); }, {"spmm", "int64"});
  expect_error([&] { spmm(nullptr, Tensor::zeros({4})); }, {"spmm"});
  SparseMatrixPtr S = random_matrix(4, 4, 2, 32);
  expect_error([&] { chebyshev_basis(A, Tensor::zeros({4, 2}), 3); }, {"chebyshev_basis", "square", "3 x 4"});
  expect_error([&] { chebyshev_basis(S, Tensor::zeros({5, 2}), 3); }, {"chebyshev_basis", "float32[5,2]", "V = 4"});
  expect_error([&] { chebyshev_basis(S, Tensor::zeros({4, 2}), 0); }, {"chebyshev_basis", "K", ">= 1"});
  expect_error([&] { chebyshev_adjoint(S, Tensor::zeros({4, 2})); }, {"chebyshev_adjoint", "[V, K, C]", "V = 4"});
}

}  // namespace
}  // namespace hf
