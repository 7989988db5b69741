// Rows of a tensor picked by a list of indices along axis 0: dataset splits, batches and bootstrap draws.
#pragma once
#include <cstdint>
#include <vector>

#include "framework/ops/index.h"

namespace hf {

// Fresh contiguous storage without autograd: the rows are data, never a node of a graph.
inline Tensor index_rows(const Tensor& x, const std::vector<int64_t>& rows) {
  return index_select(x, 0, Tensor::from_vector<int64_t>(rows, {static_cast<int64_t>(rows.size())})).contiguous_copy();
}

}  // namespace hf
