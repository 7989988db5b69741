// The low-resolution inputs super-resolution trains and is measured on when a dataset has no maps at the lower
// resolution (paper §3.5 fine-tunes on pairs; Real-ESRGAN's paired-data fine-tuning, spec §7.2): the high-resolution
// map optionally blurred by a Gaussian (edges repeated), then shrunk by bicubic with antialias (torch's
// interpolate(..., "bicubic", antialias=True), close to the MATLAB imresize BasicSR pairs are made with). Noise,
// when a config asks for it, is drawn per batch by the trainer.
#pragma once
#include <cstdint>

#include "framework/core/tensor.h"

namespace hf::superres {

// hi [N, C, H, W] (H, W multiples of scale) -> [N, C, H / scale, W / scale]; blur_sigma 0: no blur.
Tensor degrade(const Tensor& hi, int64_t scale, double blur_sigma = 0.0);

// A separable Gaussian blur of x [N, C, H, W] with taps out to 3 sigma, edges repeated; no graph.
Tensor gaussian_blur(const Tensor& x, double sigma);

}  // namespace hf::superres
