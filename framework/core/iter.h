// Strided iteration for kernels: visits every element of a shape for N operands with their own strides,
// in runs along the innermost (coalesced) dimension, handing runs to the thread pool.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "framework/core/shape.h"
#include "framework/core/threads.h"

namespace hf {

template <size_t N>
using Offsets = std::array<int64_t, N>;

// body(offsets, n, inner_strides): process n elements starting at offsets[k] for operand k, stepping by
// inner_strides[k]. strides[k] has one entry per dimension of `shape` (0 for broadcast dimensions).
template <size_t N, typename Body>
void for_each_run(const Shape& shape, const std::array<Shape, N>& strides, Body&& body, bool parallel = true) {
  const int64_t total = shape_numel(shape);
  if (total == 0) return;
  // Walk the dimensions in the memory order of operand 0 (the output), so a channels-last output is written in
  // unit-stride runs instead of runs along W with stride C; every element is still visited once.
  std::vector<size_t> order(shape.size());
  for (size_t d = 0; d < order.size(); ++d) order[d] = d;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return strides[0][a] > strides[0][b]; });
  // Coalesce dimensions that are contiguous with their inner neighbour for every operand; drop size-1 dims.
  Shape dims;
  std::array<Shape, N> st;
  for (size_t d : order) {
    if (shape[d] == 1) continue;
    bool merge = !dims.empty();
    for (size_t k = 0; k < N && merge; ++k) merge = st[k].back() == strides[k][d] * shape[d];
    if (merge) {
      dims.back() *= shape[d];
      for (size_t k = 0; k < N; ++k) st[k].back() = strides[k][d];
    } else {
      dims.push_back(shape[d]);
      for (size_t k = 0; k < N; ++k) st[k].push_back(strides[k][d]);
    }
  }
  if (dims.empty()) {
    dims.push_back(1);
    for (size_t k = 0; k < N; ++k) st[k].push_back(0);
  }
  const size_t nd = dims.size();
  const int64_t inner = dims[nd - 1];
  Offsets<N> inner_stride;
  for (size_t k = 0; k < N; ++k) inner_stride[k] = st[k][nd - 1];
  constexpr int64_t kChunk = 1 << 14;
  const int64_t chunk = std::min(inner, kChunk);
  const int64_t nchunks = (inner + chunk - 1) / chunk;
  const int64_t outer = total / inner;
  auto unit = [&](int64_t u) {
    int64_t row = u / nchunks, c = u % nchunks;
    Offsets<N> off{};
    for (size_t d = nd - 1; d-- > 0;) {
      int64_t i = row % dims[d];
      row /= dims[d];
      for (size_t k = 0; k < N; ++k) off[k] += i * st[k][d];
    }
    int64_t start = c * chunk;
    for (size_t k = 0; k < N; ++k) off[k] += start * inner_stride[k];
    body(off, std::min(chunk, inner - start), inner_stride);
  };
  parallel_for(outer * nchunks, unit, parallel && total >= (1 << 15));
}

// Strides of `strides` (for `shape`) seen from a broadcast target shape `target` (0 on broadcast dims).
inline Shape broadcast_strides(const Shape& shape, const Shape& strides, const Shape& target) {
  Shape out(target.size(), 0);
  size_t lead = target.size() - shape.size();
  for (size_t i = 0; i < shape.size(); ++i) out[lead + i] = shape[i] == 1 ? 0 : strides[i];
  return out;
}

}  // namespace hf
