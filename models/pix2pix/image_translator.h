// The generator interface the translator trainer is generic over (paper §3.3-3.4: G_A, G_C, G_Es, G_En; and the
// super-resolution network after them): a module mapping an image batch [N, in, H, W] to [N, out, H', W'].
#pragma once
#include <cstdint>

#include "framework/core/rng.h"
#include "framework/nn/module.h"

namespace hf::pix2pix {

class ImageTranslator : public Module {
 public:
  // `noise` feeds the training-time randomness (dropout); it is not touched in eval mode, and may then be null.
  virtual Tensor forward(const Tensor& x, Generator* noise) const = 0;
  virtual int64_t in_channels() const = 0;
  virtual int64_t out_channels() const = 0;
  // Input heights and widths must be multiples of this (2^depth for a U-Net).
  virtual int64_t size_multiple() const = 0;
  // Output size / input size (1 for the translators, 2 or 4 for super-resolution).
  virtual int64_t scale() const { return 1; }
};

}  // namespace hf::pix2pix
