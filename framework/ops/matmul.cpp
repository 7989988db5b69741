#include "framework/ops/matmul.h"

#include <Eigen/Core>

#include "framework/autograd/node.h"
#include "framework/core/iter.h"
#include "framework/core/threads.h"
#include "framework/ops/arith.h"
#include "framework/ops/broadcast.h"
#include "framework/ops/shape.h"

namespace hf {

namespace {

template <typename T>
using RowMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using ColMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;
using Outer = Eigen::OuterStride<>;

// Calls f(matrix) with an Eigen map of the [rows, cols] matrix at p with element strides (rs, cs); one of
// them must be 1 (callers make the operand contiguous otherwise).
template <typename T, typename F>
void with_map(const T* p, int64_t rows, int64_t cols, int64_t rs, int64_t cs, F&& f) {
  if (cs == 1 || cols == 1) {
    f(Eigen::Map<const RowMat<T>, 0, Outer>(p, rows, cols, Outer(rs)));
  } else {
    f(Eigen::Map<const ColMat<T>, 0, Outer>(p, rows, cols, Outer(cs)));
  }
}

bool mappable(const Tensor& t) {
  const int64_t d = t.dim();
  return t.strides()[d - 1] == 1 || t.shape()[d - 1] == 1 || t.strides()[d - 2] == 1 || t.shape()[d - 2] == 1;
}

// [batch..., n, k] x [batch..., k, m] -> [batch..., n, m], batch dimensions broadcast.
Tensor batched_matmul(const Tensor& a_in, const Tensor& b_in) {
  HF_CHECK(a_in.dtype() == b_in.dtype(), "matmul: dtype mismatch between ", a_in.describe(), " and ", b_in.describe());
  const int64_t n = a_in.size(-2), k = a_in.size(-1), k2 = b_in.size(-2), m = b_in.size(-1);
  HF_CHECK(k == k2, "matmul: inner dimensions differ, ", a_in.describe(), " @ ", b_in.describe());
  Shape ba(a_in.shape().begin(), a_in.shape().end() - 2), bb(b_in.shape().begin(), b_in.shape().end() - 2);
  Shape batch = broadcast_shapes(ba, bb, "matmul");
  Tensor a = a_in, b = b_in;
  {
    GradModeGuard no_grad(false);
    if (!mappable(a)) a = a.contiguous_copy();
    if (!mappable(b)) b = b.contiguous_copy();
  }
  Shape out_shape = batch;
  out_shape.push_back(n);
  out_shape.push_back(m);
  // Every block below overwrites its rows, so only an empty inner dimension needs zeros.
  Tensor out = k == 0 ? Tensor::zeros(out_shape, a.dtype()) : Tensor::empty(out_shape, a.dtype());
  const int64_t nbatch = shape_numel(batch);
  Shape sa = broadcast_strides(ba, Shape(a.strides().begin(), a.strides().end() - 2), batch);
  Shape sb = broadcast_strides(bb, Shape(b.strides().begin(), b.strides().end() - 2), batch);
  const int64_t ars = a.strides()[a.dim() - 2], acs = a.strides()[a.dim() - 1];
  const int64_t brs = b.strides()[b.dim() - 2], bcs = b.strides()[b.dim() - 1];
  if (k == 0 || n == 0 || m == 0) return out;
  dispatch_float(a.dtype(), "matmul", [&]<typename T>() {
    const T* pa = static_cast<const T*>(a.storage()->data()) + a.offset();
    const T* pb = static_cast<const T*>(b.storage()->data()) + b.offset();
    T* po = out.data<T>();
    // One product: rows [r0, r1) of batch entry `bi`.
    auto product = [&](int64_t bi, int64_t r0, int64_t r1) {
      int64_t oa = 0, ob = 0, rem = bi;
      for (size_t d = batch.size(); d-- > 0;) {
        int64_t i = rem % batch[d];
        rem /= batch[d];
        oa += i * sa[d];
        ob += i * sb[d];
      }
      Eigen::Map<RowMat<T>> o(po + bi * n * m + r0 * m, r1 - r0, m);
      with_map(pa + oa + r0 * ars, r1 - r0, k, ars, acs, [&](const auto& A) {
        with_map(pb + ob, k, m, brs, bcs, [&](const auto& B) { o.noalias() = A * B; });
      });
    };
    // Fixed blocks of rows, whatever the thread count: each output element is computed by the same Eigen
    // call with the same blocking, so results do not depend on how many threads share the work.
    constexpr int64_t kRows = 128;
    const int64_t blocks = (n + kRows - 1) / kRows;
    const bool big = nbatch * n * m * k >= (1 << 16);
    parallel_for(nbatch * blocks, [&](int64_t u) {
      const int64_t bi = u / blocks, r0 = (u % blocks) * kRows;
      product(bi, r0, std::min(n, r0 + kRows));
    }, big);
  });
  return out;
}

Tensor matmul_nd(const Tensor& a, const Tensor& b) {
  Tensor y = batched_matmul(a, b);
  Shape sa = a.shape(), sb = b.shape();
  return record("matmul", {a, b}, y, {a, b}, [sa, sb](const BackwardContext& c) {
    Tensor ga, gb;
    if (c.needs_input_grad(0)) ga = sum_to(matmul_nd(c.grad(), transpose(c.saved(1), -1, -2)), sa);
    if (c.needs_input_grad(1)) gb = sum_to(matmul_nd(transpose(c.saved(0), -1, -2), c.grad()), sb);
    return Tensors{ga, gb};
  });
}

}  // namespace

Tensor matmul(const Tensor& a, const Tensor& b) {
  HF_CHECK(a.dim() >= 1 && b.dim() >= 1, "matmul: operands must have at least one dimension, got ", a.describe(),
           " @ ", b.describe());
  if (a.dim() == 1 && b.dim() == 1) return reshape(matmul_nd(unsqueeze(a, 0), unsqueeze(b, 1)), {});
  if (a.dim() == 1) return squeeze(matmul_nd(unsqueeze(a, 0), b), -2);
  if (b.dim() == 1) return squeeze(matmul_nd(a, unsqueeze(b, 1)), -1);
  return matmul_nd(a, b);
}

Tensor linear(const Tensor& x, const Tensor& weight, const Tensor& bias) {
  HF_CHECK(weight.dim() == 2, "linear: weight must be [out, in], got ", weight.describe());
  HF_CHECK(x.dim() >= 1 && x.size(-1) == weight.size(1), "linear: input ", x.describe(), " does not match weight ",
           weight.describe(), " (last dimension must be ", weight.size(1), ")");
  HF_CHECK(!bias.defined() || (bias.dim() == 1 && bias.size(0) == weight.size(0)), "linear: bias ", bias.describe(),
           " does not match weight ", weight.describe());
  Tensor y = matmul(x, transpose(weight, 0, 1));
  return bias.defined() ? y + bias : y;
}

}  // namespace hf
