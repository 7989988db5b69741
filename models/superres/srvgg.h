// Real-ESRGAN's compact generator SRVGGNetCompact (xinntao/Real-ESRGAN realesrgan/archs/srvgg_arch.py; the
// realesr-general-x4v3 network), the fast alternative to RRDBNet for paper §3.5's upscaling: body.0 a 3x3 conv
// in -> num_feat, then num_conv 3x3 convs num_feat -> num_feat, each conv followed by its own activation (PReLU
// with one slope a channel, initialised 0.25; or relu, or lrelu 0.1), a last 3x3 conv to out * upscale^2,
// pixel-shuffle, plus the nearest-upsampled input. Parameter names are Real-ESRGAN's: body.<i>.weight / .bias
// (convs at even i, the PReLU slopes at odd i).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/rng.h"
#include "framework/io/config/options.h"
#include "framework/nn/conv2d.h"
#include "models/pix2pix/image_translator.h"

namespace hf::superres {

inline constexpr const char* kSrvggType = "srvgg";

struct SrvggOptions {
  int64_t scale = 4;          // Real-ESRGAN's upscale
  int64_t num_feat = 64;
  int64_t num_conv = 16;      // 32 in realesr-general-x4v3
  std::string act_type = "prelu";
};

// The `model: {type: srvgg}` keys.
const OptionList<SrvggOptions>& srvgg_options();

class Prelu : public Module {
 public:
  Prelu(int64_t channels, DType dtype);  // torch.nn.PReLU(num_parameters=channels): weight 0.25
  Tensor forward(const Tensor& x) const;
  Tensor weight;
};

class SrvggNetCompact : public pix2pix::ImageTranslator {
 public:
  SrvggNetCompact(int64_t in_channels, int64_t out_channels, const SrvggOptions& opt, Generator& gen,
                  DType dtype = DType::f32);

  // x [N, in, H, W] -> [N, out, H scale, W scale]; `noise` is unused.
  Tensor forward(const Tensor& x, Generator* noise = nullptr) const override;
  int64_t in_channels() const override { return in_; }
  int64_t out_channels() const override { return out_; }
  int64_t size_multiple() const override { return 1; }
  int64_t scale() const override { return opt_.scale; }
  const SrvggOptions& options() const { return opt_; }

 private:
  // Layer i's activation, fused into its conv at inference.
  ConvActivation activation(size_t i, DType dtype) const;

  int64_t in_, out_;
  SrvggOptions opt_;
  std::vector<std::shared_ptr<Conv2d>> convs_;
  std::vector<std::shared_ptr<Prelu>> prelus_;  // empty unless act_type is prelu
};

}  // namespace hf::superres
