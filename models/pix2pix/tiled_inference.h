// Tiled inference with cross-fading (paper §3.4: G_En "first predicts a displacement map with a patch-based
// approach"; spec §6.2): a fully convolutional network run on overlapping tiles of a large map, each tile's output
// weighted by a window that rises as a Hann half-period over `overlap` pixels at every side shared with a
// neighbour (1 elsewhere, never 0), and the weighted outputs normalised by the summed weights, so no seam shows.
// A network whose value at a pixel depends only on pixels within r gives the untiled result wherever every tile
// covering the pixel holds it at least r pixels inside its edges shared with neighbours (tested).
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "framework/core/tensor.h"

namespace hf::pix2pix {

// Tile origins along an axis of `size`: 0, step, 2 step, ... with step = tile - overlap, the last tile ending at
// `size` (one tile at 0 when size <= tile).
std::vector<int64_t> tile_starts(int64_t size, int64_t tile, int64_t overlap);

// f applied to every tile of x [N, C, H, W] (f: [N, C, t, t] -> [N, C', t, t]), blended: float32 [N, C', H, W].
// tile: the tile side (H, W >= tile, or the whole map is one tile); 0 <= overlap < tile. Runs without a graph.
Tensor tiled_apply(const Tensor& x, int64_t tile, int64_t overlap, const std::function<Tensor(const Tensor&)>& f);

}  // namespace hf::pix2pix
