// Real-ESRGAN's discriminator UNetDiscriminatorSN (paper §3.5's fine-tuning, the optional GAN term; Real-ESRGAN
// realesrgan/archs/discriminator_arch.py; spec §7.2): conv0 3x3, three spectral-normalised k4s2 convs down
// (nf -> 2 nf -> 4 nf -> 8 nf, no bias), three bilinear x2 + SN 3x3 conv stages up with additive skips, two SN
// 3x3 convs, conv9 3x3 to one per-pixel logit; lrelu 0.2 after every conv but conv9. Names conv0 ... conv9, with
// weight_orig / weight_u / weight_v under spectral norm as torch.nn.utils.spectral_norm stores them.
#pragma once
#include <cstdint>
#include <memory>

#include "framework/core/rng.h"
#include "framework/io/config/options.h"
#include "framework/nn/conv2d.h"

namespace hf::superres {

struct UnetDiscriminatorOptions {
  int64_t num_feat = 64;
  bool skip_connection = true;
};

// The `discriminator: {type: unet_sn}` keys.
const OptionList<UnetDiscriminatorOptions>& unet_discriminator_options();

class UnetDiscriminatorSN : public Module {
 public:
  UnetDiscriminatorSN(int64_t in_channels, const UnetDiscriminatorOptions& opt, Generator& gen,
                      DType dtype = DType::f32);
  // x [N, in, H, W] (H, W multiples of 8) -> logits [N, 1, H, W].
  Tensor forward(const Tensor& x) const;
  int64_t in_channels() const { return in_; }

 private:
  int64_t in_;
  UnetDiscriminatorOptions opt_;
  std::shared_ptr<Conv2d> conv_[10];
};

}  // namespace hf::superres
