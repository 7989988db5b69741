// One super-resolution network on one whole map (paper §3.5), as `maps upscale` and the pipeline's heads run it: the
// map padded at the bottom and right by edge repetition to the network's size multiple, upscaled tile by tile
// (tiled_upscale.h, Real-ESRGAN's tile_process), and the output cropped back to scale x the map's own size.
#pragma once
#include <cstdint>
#include <functional>

#include "framework/core/tensor.h"
#include "models/pix2pix/image_translator.h"
#include "models/superres/tiled_upscale.h"

namespace hf::superres {

// G (eval mode) on image [C, H, W] float32 (network values) -> [C', H s, W s] float32 (s = G.scale()).
Tensor upscale_image(const pix2pix::ImageTranslator& G, const Tensor& image, const TileOptions& opt = {},
                     const std::function<void(int64_t, int64_t)>& progress = {});

}  // namespace hf::superres
