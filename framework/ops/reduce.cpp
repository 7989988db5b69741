#include "framework/ops/reduce.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "framework/autograd/node.h"
#include "framework/core/threads.h"
#include "framework/ops/arith.h"
#include "framework/ops/broadcast.h"
#include "framework/ops/index.h"
#include "framework/ops/kernels.h"
#include "framework/ops/shape.h"

namespace hf {

std::vector<int64_t> normalize_axes(const std::vector<int64_t>& axes, int64_t ndim, const char* op) {
  std::vector<int64_t> out;
  if (axes.empty()) {
    for (int64_t i = 0; i < ndim; ++i) out.push_back(i);
    return out;
  }
  for (int64_t a : axes) {
    HF_CHECK(ndim > 0, op, ": axis ", a, " given for a 0-d tensor");
    out.push_back(wrap_axis(a, ndim, op));
  }
  std::sort(out.begin(), out.end());
  HF_CHECK(std::adjacent_find(out.begin(), out.end()) == out.end(), op, ": an axis is repeated");
  return out;
}

Shape reduced_shape(const Shape& shape, const std::vector<int64_t>& axes, bool keepdim) {
  Shape out;
  for (size_t i = 0; i < shape.size(); ++i) {
    bool reduced = std::find(axes.begin(), axes.end(), static_cast<int64_t>(i)) != axes.end();
    if (!reduced) out.push_back(shape[i]);
    else if (keepdim) out.push_back(1);
  }
  return out;
}

namespace {

// Sums rows of a contiguous [K, R] block: blocks of kBlock summed in order, in the accumulator type, so
// the result is the same whichever way the work is split across threads.
template <typename T>
void sum_rows(const T* in, T* out, int64_t K, int64_t R) {
  using Acc = double;
  constexpr int64_t kBlock = 4096;
  const int64_t nb = (R + kBlock - 1) / kBlock;
  auto block_sum = [&](int64_t k, int64_t b) {
    const T* p = in + k * R + b * kBlock;
    const int64_t n = std::min(kBlock, R - b * kBlock);
    Acc s = 0;
    for (int64_t i = 0; i < n; ++i) s += p[i];
    return s;
  };
  if (K >= num_threads() || nb <= 1) {
    parallel_for(K, [&](int64_t k) {
      Acc s = 0;
      for (int64_t b = 0; b < nb; ++b) s += block_sum(k, b);
      out[k] = static_cast<T>(s);
    }, K * R >= (1 << 15));
  } else {
    std::vector<Acc> partial(static_cast<size_t>(K * nb));
    parallel_for(K * nb, [&](int64_t u) { partial[u] = block_sum(u / nb, u % nb); });
    for (int64_t k = 0; k < K; ++k) {
      Acc s = 0;
      for (int64_t b = 0; b < nb; ++b) s += partial[k * nb + b];
      out[k] = static_cast<T>(s);
    }
  }
}

// A dense x whose memory (outermost first, size-1 dimensions left out) runs through the kept dimensions A, then
// the reduced ones R, then kept ones K again (K > 1), the kept ones in their logical order: a channels-last
// [N, C, H, W] summed over H, W (A = N, K = C) or over N, H, W (A = 1, K = C). Such a sum reads x in place as an
// [A, R, K] block instead of transposing it into a copy first.
struct ColumnBlock {
  int64_t A = 1, R = 1, K = 1;
};

std::optional<ColumnBlock> column_block(const Tensor& x, const std::vector<int64_t>& axes) {
  std::vector<int64_t> dims;
  for (int64_t d = 0; d < x.dim(); ++d)
    if (x.shape()[d] != 1) dims.push_back(d);
  std::stable_sort(dims.begin(), dims.end(), [&](int64_t a, int64_t b) { return x.strides()[a] > x.strides()[b]; });
  int64_t expect = 1;
  for (size_t i = dims.size(); i-- > 0;) {
    if (x.strides()[dims[i]] != expect) return std::nullopt;
    expect *= x.shape()[dims[i]];
  }
  auto reduced = [&](int64_t d) { return std::find(axes.begin(), axes.end(), d) != axes.end(); };
  ColumnBlock b;
  int stage = 0;  // 0: outer kept, 1: reduced, 2: inner kept
  int64_t last_kept = -1;
  for (int64_t d : dims) {
    const bool r = reduced(d);
    if (r && stage == 2) return std::nullopt;
    if (r) stage = 1;
    if (!r && stage == 1) stage = 2;
    if (!r) {
      if (d < last_kept) return std::nullopt;
      last_kept = d;
    }
    (stage == 0 ? b.A : stage == 1 ? b.R : b.K) *= x.shape()[d];
  }
  if (stage != 2 || b.K < 2) return std::nullopt;
  return b;
}

// out[a, k] = sum over r of in[a, r, k], in blocks of rows summed in order in double, so the result does not
// depend on how the work is split across threads.
template <typename T>
void sum_columns(const T* in, T* out, const ColumnBlock& b) {
  constexpr int64_t kRows = 256;
  const int64_t nb = (b.R + kRows - 1) / kRows;
  std::vector<double> partial(static_cast<size_t>(b.A * nb * b.K));
  parallel_for(b.A * nb, [&](int64_t u) {
    const int64_t a = u / nb, r0 = (u % nb) * kRows, r1 = std::min(b.R, r0 + kRows);
    double* acc = partial.data() + u * b.K;
    for (int64_t r = r0; r < r1; ++r) {
      const T* row = in + (a * b.R + r) * b.K;
      for (int64_t k = 0; k < b.K; ++k) acc[k] += row[k];
    }
  }, b.A * b.R * b.K >= (1 << 15));
  for (int64_t a = 0; a < b.A; ++a)
    for (int64_t k = 0; k < b.K; ++k) {
      double s = 0;
      for (int64_t i = 0; i < nb; ++i) s += partial[(a * nb + i) * b.K + k];
      out[a * b.K + k] = static_cast<T>(s);
    }
}

}  // namespace

Tensor sum(const Tensor& x, const std::vector<int64_t>& axes_in, bool keepdim) {
  std::vector<int64_t> axes = normalize_axes(axes_in, x.dim(), "sum");
  Shape out_shape = reduced_shape(x.shape(), axes, keepdim);
  Shape in_shape = x.shape();
  Shape keep_shape = reduced_shape(in_shape, axes, true);
  auto backward = [in_shape, keep_shape](const BackwardContext& c) {
    return Tensors{expand(reshape(c.grad(), keep_shape), in_shape)};
  };
  if (const std::optional<ColumnBlock> cb = column_block(x, axes)) {
    Tensor y = Tensor::empty(out_shape, x.dtype());
    dispatch_float(x.dtype(), "sum", [&]<typename T>() { sum_columns<T>(kernels::base_ptr<T>(x), y.data<T>(), *cb); });
    return record("sum", {x}, y, {}, backward);
  }
  // Reduced axes last, then one contiguous [K, R] block.
  std::vector<int64_t> perm;
  for (int64_t i = 0; i < x.dim(); ++i)
    if (std::find(axes.begin(), axes.end(), i) == axes.end()) perm.push_back(i);
  for (int64_t a : axes) perm.push_back(a);
  Tensor block;
  {
    GradModeGuard no_grad(false);
    block = contiguous(permute(x, perm));
  }
  const int64_t K = shape_numel(out_shape);
  const int64_t R = K == 0 ? 0 : x.numel() / std::max<int64_t>(K, 1);
  Tensor y = Tensor::empty(out_shape, x.dtype());
  dispatch_float(x.dtype(), "sum", [&]<typename T>() {
    if (R == 0) {
      std::fill(y.data<T>(), y.data<T>() + K, T(0));
      return;
    }
    sum_rows<T>(block.data<T>(), y.data<T>(), K, R);
  });
  return record("sum", {x}, y, {}, backward);
}

Tensor sum(const Tensor& x) { return sum(x, {}, false); }

Tensor mean(const Tensor& x, const std::vector<int64_t>& axes_in, bool keepdim) {
  std::vector<int64_t> axes = normalize_axes(axes_in, x.dim(), "mean");
  int64_t n = 1;
  for (int64_t a : axes) n *= x.shape()[a];
  HF_CHECK(n > 0, "mean: reducing ", x.describe(), " over an empty axis");
  return mul(sum(x, axes, keepdim), 1.0 / static_cast<double>(n));
}

Tensor mean(const Tensor& x) { return mean(x, {}, false); }

Tensor max(const Tensor& x, const std::vector<int64_t>& axes_in, bool keepdim) {
  HF_CHECK(x.defined(), "max: undefined input");
  std::vector<int64_t> axes = normalize_axes(axes_in, x.dim(), "max");
  int64_t R = 1;
  for (int64_t a : axes) R *= x.shape()[a];
  HF_CHECK(R > 0, "max: reducing ", x.describe(), " over an empty axis");
  Shape out_shape = reduced_shape(x.shape(), axes, keepdim);
  const int64_t K = shape_numel(out_shape);
  // Reduced axes last as one [K, R] block; the value is a gather of each row's first maximum, so the
  // gradient is scatter_add(zeros, 1, argmax, g) (gather's backward) routed back through reshape/permute.
  std::vector<int64_t> perm;
  for (int64_t i = 0; i < x.dim(); ++i)
    if (std::find(axes.begin(), axes.end(), i) == axes.end()) perm.push_back(i);
  for (int64_t a : axes) perm.push_back(a);
  Tensor block = reshape(contiguous(permute(x, perm)), {K, R});
  Tensor argmax = Tensor::empty({K, 1}, DType::i64);
  dispatch_float(x.dtype(), "max", [&]<typename T>() {
    const T* p = block.data<T>();
    int64_t* ip = argmax.data<int64_t>();
    parallel_for(K, [&](int64_t k) {
      const T* row = p + k * R;
      int64_t best = 0;
      // NaN wins (and the first NaN stays), as in torch.
      for (int64_t r = 1; r < R && !std::isnan(row[best]); ++r)
        if (row[r] > row[best] || std::isnan(row[r])) best = r;
      ip[k] = best;
    }, K * R >= (1 << 15));
  });
  return reshape(gather(block, 1, argmax), out_shape);
}

Tensor max(const Tensor& x) { return max(x, {}, false); }

Tensor var(const Tensor& x, const std::vector<int64_t>& axes_in, bool keepdim, int64_t correction) {
  HF_CHECK(x.defined(), "var: undefined input");
  std::vector<int64_t> axes = normalize_axes(axes_in, x.dim(), "var");
  int64_t n = 1;
  for (int64_t a : axes) n *= x.shape()[a];
  HF_CHECK(n - correction > 0, "var: ", n, " elements per group of ", x.describe(), " leave no degrees of freedom",
           " with correction ", correction);
  Tensor d = sub(x, mean(x, axes, /*keepdim=*/true));
  return mul(sum(mul(d, d), axes, keepdim), 1.0 / static_cast<double>(n - correction));
}

}  // namespace hf
