// SPADE's multi-scale PatchGAN discriminator (paper §3.3: "the multi-scale discriminator from SPADE"; Park et al.
// 2019; NVlabs/SPADE models/networks/discriminator.py MultiscaleDiscriminator / NLayerDiscriminator; spec §4.3),
// with its state-dict names (discriminator_0.model1.0.0.weight_orig ...). Per scale: conv k4 s2 -> lrelu(0.2), then
// n_layers - 1 blocks conv -> norm -> lrelu with channels doubling up to 512 (the last of them stride 1), then a
// 1-channel conv k4 s1; padding 2. `spectralinstance`: spectral norm on the middle convs (no bias), then instance
// norm. Scale i + 1 sees avg_pool(3, stride 2, pad 1, count_include_pad false) of scale i's input. Every
// intermediate output is returned (feature matching).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/rng.h"
#include "framework/io/config/options.h"
#include "framework/nn/module.h"
#include "framework/nn/module_list.h"

namespace hf::pix2pix {

struct PatchDiscriminatorOptions {
  int64_t num_D = 2;                      // scales
  int64_t n_layers = 4;                   // n_layers_D
  int64_t ndf = 64;                       // channels of the first layer
  std::string norm = "spectralinstance";  // spectralinstance | spectral | instance | none
};

// The `discriminator: {type: multiscale_patch}` keys.
const OptionList<PatchDiscriminatorOptions>& patch_discriminator_options();

class NLayerDiscriminator;

// features[scale][layer]: every layer's output, the last one being the patch logits [N, 1, h, w].
using DiscriminatorOutputs = std::vector<std::vector<Tensor>>;

class MultiscaleDiscriminator : public Module {
 public:
  MultiscaleDiscriminator(int64_t in_channels, const PatchDiscriminatorOptions& opt, Generator& gen,
                          DType dtype = DType::f32);
  // x [N, in, H, W] (concat(condition, image)) -> the outputs of every scale.
  DiscriminatorOutputs forward(const Tensor& x) const;
  int64_t in_channels() const { return in_; }
  const PatchDiscriminatorOptions& options() const { return opt_; }

 private:
  int64_t in_;
  PatchDiscriminatorOptions opt_;
  std::vector<std::shared_ptr<NLayerDiscriminator>> scales_;
};

}  // namespace hf::pix2pix
