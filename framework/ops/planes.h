// Helpers shared by the per-plane image kernels (pooling, resampling): the NCHW geometry of a tensor of any
// strides, outputs that keep the input's memory order (channels-last stays channels-last), and a parallel loop
// over the N·C planes, each written by one thread only (race-free and deterministic).
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "framework/core/tensor.h"
#include "framework/core/threads.h"
#include "framework/ops/kernels.h"

namespace hf::planes {

struct Geom {
  int64_t N, C, H, W;
  int64_t sN, sC, sH, sW;  // element strides
};

inline Geom geom(const Tensor& t) {
  const Shape& s = t.shape();
  const Shape& st = t.strides();
  return {s[0], s[1], s[2], s[3], st[0], st[1], st[2], st[3]};
}

// Checks that x is a floating NCHW tensor; names `op` and x otherwise.
inline void check_nchw(const Tensor& x, const char* op, const char* what = "input") {
  HF_CHECK(x.defined(), op, ": undefined ", what);
  HF_CHECK(x.dim() == 4, op, ": expected a 4-D NCHW ", what, ", got ", x.describe());
  HF_CHECK(is_floating(x.dtype()), op, ": expected a floating-point ", what, ", got ", x.describe());
}

// A dense tensor of the 4-D `shape` whose memory order follows `ref`'s (ordered by ref's strides), zeroed if asked.
inline Tensor empty_like_order(const Tensor& ref, const Shape& shape, DType dtype, bool zero = false) {
  Tensor out = kernels::empty_like_order(ref, shape, dtype);
  if (zero) {
    unsigned char* p = static_cast<unsigned char*>(out.storage()->data());
    std::fill(p, p + shape_numel(shape) * static_cast<int64_t>(dtype_size(dtype)), static_cast<unsigned char>(0));
  }
  return out;
}

template <typename T>
inline const T* cbase(const Tensor& t) {
  return static_cast<const T*>(t.storage()->data()) + t.offset();
}
template <typename T>
inline T* base(const Tensor& t) {
  return static_cast<T*>(t.storage()->data()) + t.offset();
}

// body(n, c) for every plane; in parallel when the total work (planes x work_per_plane) is worth it.
template <typename Body>
void for_each_plane(int64_t N, int64_t C, int64_t work_per_plane, Body&& body) {
  parallel_for(N * C, [&](int64_t p) { body(p / C, p % C); }, N * C * work_per_plane >= (1 << 15));
}

inline constexpr int64_t kChannelBlock = 32;

// Work in units of (n, block of channels): for NCHW-like strides one channel (a plane) at a time; when both `in`
// and `out` have unit channel stride (channels-last), up to kChannelBlock contiguous channels at once, so a kernel's
// innermost loop can run over them. Calls body.template operator()<kChannelsLast>(n, c0, count); with
// kChannelsLast false, count is 1. Every unit writes its own channels only (race-free). max_block (<= kChannelBlock)
// bounds the block, for kernels whose scratch memory grows with it.
template <typename Body>
void for_each_channel_block(const Geom& in, const Geom& out, int64_t work_per_channel, Body&& body,
                            int64_t max_block = kChannelBlock) {
  const bool cl = in.sC == 1 && out.sC == 1 && in.C > 1;
  const int64_t cb = cl ? std::clamp<int64_t>(std::min(in.C, max_block), 1, kChannelBlock) : 1;
  const int64_t nblk = (in.C + cb - 1) / cb;
  for_each_plane(in.N, nblk, work_per_channel * cb, [&](int64_t n, int64_t blk) {
    const int64_t c0 = blk * cb;
    if (cl) body.template operator()<true>(n, c0, std::min(cb, in.C - c0));
    else body.template operator()<false>(n, c0, int64_t{1});
  });
}

}  // namespace hf::planes
