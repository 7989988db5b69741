#include "framework/ops/sparse.h"

#include <Eigen/SparseCore>

#include "framework/autograd/node.h"
#include "framework/core/threads.h"

namespace hf {

template <typename T>
using Csr = Eigen::SparseMatrix<T, Eigen::RowMajor, int64_t>;

struct SparseMatrix::Data {
  Csr<double> a64, at64;  // A and A^T
  Csr<float> a32, at32;   // cast once, so float32 products read float32 values

  template <typename T>
  const Csr<T>& get(bool transposed) const {
    if constexpr (std::is_same_v<T, double>) return transposed ? at64 : a64;
    else return transposed ? at32 : a32;
  }
};

SparseMatrixPtr SparseMatrix::from_triplets(int64_t rows, int64_t cols, const std::vector<int64_t>& r,
                                            const std::vector<int64_t>& c, const std::vector<double>& v) {
  HF_CHECK(rows >= 0 && cols >= 0, "SparseMatrix::from_triplets: negative size ", rows, "x", cols);
  HF_CHECK(r.size() == c.size() && r.size() == v.size(), "SparseMatrix::from_triplets: ", r.size(), " rows, ",
           c.size(), " cols and ", v.size(), " values given (must be equal)");
  std::vector<Eigen::Triplet<double, int64_t>> t;
  t.reserve(r.size());
  for (size_t k = 0; k < r.size(); ++k) {
    HF_CHECK(r[k] >= 0 && r[k] < rows && c[k] >= 0 && c[k] < cols, "SparseMatrix::from_triplets: entry ", k, " at (",
             r[k], ", ", c[k], ") is outside the ", rows, "x", cols, " matrix");
    t.emplace_back(r[k], c[k], v[k]);
  }
  auto d = std::make_shared<Data>();
  d->a64.resize(rows, cols);
  d->a64.setFromTriplets(t.begin(), t.end());  // sums duplicates
  d->a64.makeCompressed();
  d->at64 = Csr<double>(d->a64.transpose());
  d->at64.makeCompressed();
  d->a32 = d->a64.cast<float>();
  d->at32 = d->at64.cast<float>();
  return std::make_shared<const SparseMatrix>(std::move(d), false);
}

int64_t SparseMatrix::rows() const { return data_->get<double>(transposed_).rows(); }
int64_t SparseMatrix::cols() const { return data_->get<double>(transposed_).cols(); }
int64_t SparseMatrix::nnz() const { return data_->a64.nonZeros(); }

SparseMatrixPtr SparseMatrix::transpose() const { return std::make_shared<const SparseMatrix>(data_, !transposed_); }

Tensor SparseMatrix::to_dense(DType dtype) const {
  Tensor out = Tensor::zeros({rows(), cols()}, dtype);
  dispatch_float(dtype, "SparseMatrix::to_dense", [&]<typename T>() {
    const Csr<T>& m = data_->get<T>(transposed_);
    T* o = out.data<T>();
    for (int64_t i = 0; i < m.outerSize(); ++i)
      for (typename Csr<T>::InnerIterator it(m, i); it; ++it) o[i * m.cols() + it.col()] += it.value();
  });
  return out;
}

SparseMatrix::Triplets SparseMatrix::to_triplets() const {
  const Csr<double>& m = data_->get<double>(transposed_);
  Triplets t;
  t.rows.reserve(m.nonZeros());
  t.cols.reserve(m.nonZeros());
  t.values.reserve(m.nonZeros());
  for (int64_t i = 0; i < m.outerSize(); ++i)
    for (Csr<double>::InnerIterator it(m, i); it; ++it) {
      t.rows.push_back(i);
      t.cols.push_back(it.col());
      t.values.push_back(it.value());
    }
  return t;
}

namespace {

// out[b, i, :] = sum over the stored entries (i, j) of row i, in storage order, of A_ij x[b, j, :].
template <typename T>
void spmm_kernel(const Csr<T>& m, const T* x, T* out, int64_t batch, int64_t f) {
  const int64_t n = m.rows(), cols = m.cols();
  const int64_t* rowptr = m.outerIndexPtr();
  const int64_t* colidx = m.innerIndexPtr();
  const T* vals = m.valuePtr();
  const bool big = batch * (m.nonZeros() + n) * f >= (1 << 15);
  parallel_for(batch * n, [&](int64_t u) {
    const int64_t b = u / n, i = u % n;
    T* o = out + u * f;
    const T* xb = x + b * cols * f;
    for (int64_t t = 0; t < f; ++t) o[t] = T(0);
    for (int64_t k = rowptr[i]; k < rowptr[i + 1]; ++k) {
      const T a = vals[k];
      const T* xr = xb + colidx[k] * f;
      for (int64_t t = 0; t < f; ++t) o[t] += a * xr[t];
    }
  }, big);
}

}  // namespace

Tensor spmm(const SparseMatrixPtr& A, const Tensor& x) {
  HF_CHECK(A != nullptr, "spmm: null sparse matrix");
  HF_CHECK(x.defined(), "spmm: undefined dense operand");
  const int64_t n = A->rows(), m = A->cols();
  const std::string ashape = "sparse[" + std::to_string(n) + "," + std::to_string(m) + "]";
  HF_CHECK(x.dim() >= 1 && x.dim() <= 3, "spmm: dense operand must be [m], [m, f] or [batch, m, f]; got ",
           ashape, " @ ", x.describe());
  const int64_t row_axis = x.dim() == 3 ? 1 : 0;
  HF_CHECK(x.size(row_axis) == m, "spmm: inner dimensions differ, ", ashape, " @ ", x.describe());
  const int64_t batch = x.dim() == 3 ? x.size(0) : 1;
  const int64_t f = x.dim() >= 2 ? x.size(-1) : 1;
  Shape out_shape = x.shape();
  out_shape[row_axis] = n;
  Tensor xc = x.is_contiguous() ? x : x.contiguous_copy();
  Tensor y = Tensor::empty(out_shape, x.dtype());
  dispatch_float(x.dtype(), "spmm", [&]<typename T>() {
    spmm_kernel<T>(A->data().get<T>(A->transposed()), xc.data<T>(), y.data<T>(), batch, f);
  });
  SparseMatrixPtr At = A->transpose();
  return record("spmm", {x}, y, {}, [At](const BackwardContext& c) { return Tensors{spmm(At, c.grad())}; });
}

}  // namespace hf
