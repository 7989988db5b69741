#include "framework/ops/sparse.h"

#include <algorithm>
#include <vector>

#include <Eigen/Core>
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

// Rows of one strided block vector: v[i] = p[i * stride] (C values each).
template <typename T>
struct Rows {
  const T* p;
  int64_t stride;
  const T* row(int64_t i) const { return p + i * stride; }
};

// dst[i, :] = scale * sum_j A_ij src[j, :] + add[i, :] - sub[i, :] for rows [r0, r1) (add / sub may be null); each
// row sums its entries in storage order. W > 0: the channel count is W (the sums stay in registers); W = 0: c.
template <typename T, int64_t W>
void chebyshev_hop_rows(const Csr<T>& m, int64_t r0, int64_t r1, T scale, Rows<T> src, Rows<T> add, Rows<T> sub,
                        T* dst, int64_t dst_stride, int64_t c) {
  const int64_t* rowptr = m.outerIndexPtr();
  const int64_t* colidx = m.innerIndexPtr();
  const T* vals = m.valuePtr();
  if constexpr (W > 0) {
    using Vec = Eigen::Array<T, W, 1>;  // fixed width: Eigen keeps the sums in vector registers
    using In = Eigen::Map<const Vec, Eigen::Unaligned>;
    for (int64_t i = r0; i < r1; ++i) {
      Vec acc = Vec::Zero();
      for (int64_t k = rowptr[i]; k < rowptr[i + 1]; ++k) acc += vals[k] * In(src.row(colidx[k]));
      acc *= scale;
      if (add.p != nullptr) acc += In(add.row(i));
      if (sub.p != nullptr) acc -= In(sub.row(i));
      Eigen::Map<Vec, Eigen::Unaligned>(dst + i * dst_stride) = acc;
    }
  } else {
    std::vector<T> acc(static_cast<size_t>(c));
    for (int64_t i = r0; i < r1; ++i) {
      std::fill(acc.begin(), acc.end(), T(0));
      for (int64_t k = rowptr[i]; k < rowptr[i + 1]; ++k) {
        const T a = vals[k];
        const T* xr = src.row(colidx[k]);
        for (int64_t t = 0; t < c; ++t) acc[static_cast<size_t>(t)] += a * xr[t];
      }
      T* o = dst + i * dst_stride;
      const T* ar = add.p != nullptr ? add.row(i) : nullptr;
      const T* sr = sub.p != nullptr ? sub.row(i) : nullptr;
      for (int64_t t = 0; t < c; ++t) {
        T v = acc[static_cast<size_t>(t)] * scale;
        if (ar != nullptr) v += ar[t];
        if (sr != nullptr) v -= sr[t];
        o[t] = v;
      }
    }
  }
}

template <typename T>
void chebyshev_hop(const Csr<T>& m, int64_t r0, int64_t r1, T scale, Rows<T> src, Rows<T> add, Rows<T> sub, T* dst,
                   int64_t dst_stride, int64_t c) {
  switch (c) {  // the widths of COMA's and the part VAE's layers
    case 3: return chebyshev_hop_rows<T, 3>(m, r0, r1, scale, src, add, sub, dst, dst_stride, c);
    case 8: return chebyshev_hop_rows<T, 8>(m, r0, r1, scale, src, add, sub, dst, dst_stride, c);
    case 16: return chebyshev_hop_rows<T, 16>(m, r0, r1, scale, src, add, sub, dst, dst_stride, c);
    case 32: return chebyshev_hop_rows<T, 32>(m, r0, r1, scale, src, add, sub, dst, dst_stride, c);
    case 64: return chebyshev_hop_rows<T, 64>(m, r0, r1, scale, src, add, sub, dst, dst_stride, c);
    default: return chebyshev_hop_rows<T, 0>(m, r0, r1, scale, src, add, sub, dst, dst_stride, c);
  }
}

// Runs every hop of every batch element: hop by hop over blocks of rows of all batch elements when the
// batch is smaller than the pool, else one batch element a thread with all its hops (no barrier between hops).
// hops(r0, r1, b, h) does hop h of batch element b on rows [r0, r1); the rows of a hop only read the previous hops.
template <typename Hop>
void run_hops(int64_t batch, int64_t n, int64_t num_hops, int64_t work, Hop&& hop) {
  const bool big = work >= (1 << 15);
  if (batch >= num_threads() || !big) {
    parallel_for(batch, [&](int64_t b) {
      for (int64_t h = 0; h < num_hops; ++h) hop(0, n, b, h);
    }, big && batch > 1);
    return;
  }
  constexpr int64_t kRows = 64;
  const int64_t blocks = (n + kRows - 1) / kRows;
  for (int64_t h = 0; h < num_hops; ++h)
    parallel_for(batch * blocks, [&](int64_t u) {
      const int64_t b = u / blocks, r0 = (u % blocks) * kRows;
      hop(r0, std::min(n, r0 + kRows), b, h);
    });
}

// The batch and vertex counts of a [V, ...] or [B, V, ...] operand whose trailing `tail` axes are per vertex.
struct BatchedShape {
  int64_t batch, vertices;
};

BatchedShape batched_shape(const Tensor& x, int64_t tail) {
  const bool batched = x.dim() == tail + 2;
  return {batched ? x.size(0) : 1, x.size(batched ? 1 : 0)};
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

Tensor chebyshev_basis(const SparseMatrixPtr& A, const Tensor& x, int64_t K) {
  HF_CHECK(A != nullptr, "chebyshev_basis: null sparse matrix");
  HF_CHECK(x.defined(), "chebyshev_basis: undefined input");
  HF_CHECK(K >= 1, "chebyshev_basis: K (the number of Chebyshev terms) must be >= 1, got ", K);
  HF_CHECK(A->rows() == A->cols(), "chebyshev_basis: the matrix must be square, got ", A->rows(), " x ", A->cols());
  HF_CHECK((x.dim() == 2 || x.dim() == 3) && x.size(-2) == A->rows(), "chebyshev_basis: input ", x.describe(),
           " must be [V, C] or [B, V, C] with V = ", A->rows());
  const auto [batch, n] = batched_shape(x, 1);
  const int64_t c = x.size(-1);
  Shape out_shape = x.shape();
  out_shape.insert(out_shape.end() - 1, K);
  Tensor xc = x.is_contiguous() ? x : x.contiguous_copy();
  Tensor y = Tensor::empty(out_shape, x.dtype());
  dispatch_float(x.dtype(), "chebyshev_basis", [&]<typename T>() {
    const Csr<T>& m = A->data().get<T>(A->transposed());
    const T* xp = xc.data<T>();
    T* yp = y.data<T>();
    const int64_t kc = K * c;
    // Hop 0 copies x into T_0; hop h >= 1 computes T_h.
    run_hops(batch, n, K, batch * (m.nonZeros() + n) * kc, [&](int64_t r0, int64_t r1, int64_t b, int64_t h) {
      T* yb = yp + b * n * kc;
      if (h == 0) {
        const T* xb = xp + b * n * c;
        for (int64_t i = r0; i < r1; ++i) std::copy(xb + i * c, xb + (i + 1) * c, yb + i * kc);
        return;
      }
      const Rows<T> prev{yb + (h - 1) * c, kc}, none{nullptr, 0};
      if (h == 1) chebyshev_hop<T>(m, r0, r1, T(1), prev, none, none, yb + c, kc, c);
      else chebyshev_hop<T>(m, r0, r1, T(2), prev, none, Rows<T>{yb + (h - 2) * c, kc}, yb + h * c, kc, c);
    });
  });
  SparseMatrixPtr At = A->transpose();
  return record("chebyshev_basis", {x}, y, {}, [At](const BackwardContext& ctx) {
    return Tensors{chebyshev_adjoint(At, ctx.grad())};
  });
}

Tensor chebyshev_adjoint(const SparseMatrixPtr& M, const Tensor& g) {
  HF_CHECK(M != nullptr, "chebyshev_adjoint: null sparse matrix");
  HF_CHECK(g.defined(), "chebyshev_adjoint: undefined input");
  HF_CHECK(M->rows() == M->cols(), "chebyshev_adjoint: the matrix must be square, got ", M->rows(), " x ", M->cols());
  HF_CHECK((g.dim() == 3 || g.dim() == 4) && g.size(-3) == M->rows(), "chebyshev_adjoint: input ", g.describe(),
           " must be [V, K, C] or [B, V, K, C] with V = ", M->rows());
  const auto [batch, n] = batched_shape(g, 2);
  const int64_t K = g.size(-2), c = g.size(-1), kc = K * c;
  Shape out_shape = g.shape();
  out_shape.erase(out_shape.end() - 2);
  Tensor gc = g.is_contiguous() ? g : g.contiguous_copy();
  Tensor y = Tensor::empty(out_shape, g.dtype());
  // b_{K-1} = g_{K-1} is read in place; b_{K-2} .. b_1 rotate through three scratch vectors per batch element.
  Tensor scratch = Tensor::empty({3, batch, n, c}, g.dtype());
  dispatch_float(g.dtype(), "chebyshev_adjoint", [&]<typename T>() {
    const Csr<T>& m = M->data().get<T>(M->transposed());
    const T* gp = gc.data<T>();
    T* yp = y.data<T>();
    T* sp = scratch.data<T>();
    const Rows<T> none{nullptr, 0};
    // Hop h computes b_{K-2-h} for h < K - 2, then the result; K = 1 copies g_0.
    run_hops(batch, n, std::max<int64_t>(K - 1, 1), batch * (m.nonZeros() + n) * kc,
             [&](int64_t r0, int64_t r1, int64_t b, int64_t h) {
      const T* gb = gp + b * n * kc;
      auto scratch_of = [&](int64_t k) { return sp + ((k % 3) * batch + b) * n * c; };
      auto b_vec = [&](int64_t k) -> Rows<T> {  // b_k, k in [1, K - 1]
        if (k == K - 1) return {gb + k * c, kc};
        return {scratch_of(k), c};
      };
      if (K == 1) {
        for (int64_t i = r0; i < r1; ++i) std::copy(gb + i * kc, gb + i * kc + c, yp + (b * n + i) * c);
        return;
      }
      const int64_t k = K - 2 - h;  // the b_k this hop computes; k == 0 is the result
      const Rows<T> next = b_vec(k + 1), next2 = k + 2 <= K - 1 ? b_vec(k + 2) : none;
      const Rows<T> gk{gb + k * c, kc};
      if (k == 0) chebyshev_hop<T>(m, r0, r1, T(1), next, gk, next2, yp + b * n * c, c, c);
      else chebyshev_hop<T>(m, r0, r1, T(2), next, gk, next2, scratch_of(k), c, c);
    });
  });
  SparseMatrixPtr Mt = M->transpose();
  return record("chebyshev_adjoint", {g}, y, {}, [Mt, K](const BackwardContext& ctx) {
    return Tensors{chebyshev_basis(Mt, ctx.grad(), K)};
  });
}

}  // namespace hf
