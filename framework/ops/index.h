// Index ops: index_select / index_add along one axis, gather / scatter_add (torch semantics). Index
// tensors are int64; each op's backward is another of the four, so higher derivatives come for free.
#pragma once
#include "framework/core/tensor.h"

namespace hf {

// Rows `index` (1-D) of x along `axis`.
Tensor index_select(const Tensor& x, int64_t axis, const Tensor& index);
// x with source's rows j added at rows index[j] along `axis` (out of place; repeated indices summed in order).
Tensor index_add(const Tensor& x, int64_t axis, const Tensor& index, const Tensor& source);
// out[i][j][k] = x[index[i][j][k]][j][k] for axis 0 (and likewise for other axes); index has x's rank.
Tensor gather(const Tensor& x, int64_t axis, const Tensor& index);
// x with out[index[i][j][k]][j][k] += src[i][j][k] for axis 0 (out of place; accumulated in index order).
Tensor scatter_add(const Tensor& x, int64_t axis, const Tensor& index, const Tensor& src);

}  // namespace hf
