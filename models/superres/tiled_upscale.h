// Tiled upscaling as Real-ESRGAN's inference does it (paper §3.5: 256 -> 1024 -> 4096 maps; xinntao/Real-ESRGAN
// realesrgan/utils.py RealESRGANer.tile_process; spec §7.2 "Inference"): the input is cut into tile x tile blocks,
// each run with `pad` more input pixels on every side (clipped at the image border), and only the block's own
// scale x tile output pixels are kept. With a pad at least the network's receptive radius (in input pixels), the
// result equals the untiled one up to float rounding (tested); with less, seams can show. The tiles are
// independent and run on the thread pool (one tile a thread), without a graph, so the memory beyond the output is
// the working set of one padded tile a thread (for RRDBNet x4 at tile 128, two [64, 592, 592] activations).
#pragma once
#include <cstdint>
#include <functional>

#include "framework/core/tensor.h"
#include "models/pix2pix/image_translator.h"

namespace hf::superres {

struct TileOptions {
  int64_t tile = 128;  // input pixels a side; 0: the whole image at once
  int64_t pad = 10;    // Real-ESRGAN's tile_pad
  int64_t max_tiles = 0;  // > 0: only the first max_tiles tiles (row-major), the rest of the output unset: timing
                          // a part of a large map (bench/superres/upscale_tiles.cpp, bench/superres_torch.py)
};

// G (eval mode) on x [N, C, H, W] float32 -> [N, C', H s, W s] float32 (s = G.scale()), without a graph.
// H and W must be multiples of G.size_multiple(), and so must the tile (rounded up to it otherwise).
// `progress(done, total)` is called after each tile when given (from the calling thread only).
Tensor tiled_upscale(const pix2pix::ImageTranslator& G, const Tensor& x, const TileOptions& opt,
                     const std::function<void(int64_t, int64_t)>& progress = {});

}  // namespace hf::superres
