// pix2pix's U-Net generator (paper §3.3: "pix2pix ... with a U-Net"; Isola et al. 2017; junyanz/pytorch-CycleGAN-
// and-pix2pix models/networks.py UnetGenerator / UnetSkipConnectionBlock; spec §4.2), with its state-dict names
// (model.model.1.model.3...), so converted pix2pix weights load unchanged. Level i (0 outermost) has
// ngf * min(2^i, 8) inner channels; every block is k4s2p1; down path lrelu(0.2) -> conv -> norm, up path relu ->
// conv-transpose -> norm (outermost: no down lrelu or norm, up ends in tanh; innermost: no down norm); every
// non-outermost block returns concat(x, block(x)); dropout 0.5 after the up-norm of levels 4 .. depth-2
// (pix2pix's num_downs - 5 blocks next to the innermost). Convs carry a bias only when the norm is not batch norm.
// depth = num_downs: unet_256 is depth 8, unet_128 depth 7; inputs must be multiples of 2^depth.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/rng.h"
#include "framework/io/config/options.h"
#include "framework/nn/module.h"
#include "models/pix2pix/image_translator.h"

namespace hf::pix2pix {

struct UnetOptions {
  int64_t depth = 8;           // num_downs
  int64_t ngf = 64;            // channels of the outermost level
  std::string norm = "batch";  // batch | instance | none
  bool dropout = true;         // pix2pix's use_dropout (training only; eval mode is deterministic)
  double init_gain = 0.02;     // weights ~ N(0, gain), batch-norm scale ~ N(1, gain), biases 0 (pix2pix init_weights)
};

// The `model: {type: unet}` keys.
const OptionList<UnetOptions>& unet_options();

class UnetBlock;

class UnetGenerator : public ImageTranslator {
 public:
  UnetGenerator(int64_t in_channels, int64_t out_channels, const UnetOptions& opt, Generator& gen,
                DType dtype = DType::f32);

  // x [N, in, H, W] with H, W multiples of 2^depth -> [N, out, H, W] in (-1, 1).
  Tensor forward(const Tensor& x, Generator* noise) const override;
  int64_t in_channels() const override { return in_; }
  int64_t out_channels() const override { return out_; }
  int64_t size_multiple() const override { return int64_t{1} << opt_.depth; }
  const UnetOptions& options() const { return opt_; }

 private:
  int64_t in_, out_;
  UnetOptions opt_;
  std::shared_ptr<UnetBlock> model_;
};

}  // namespace hf::pix2pix
