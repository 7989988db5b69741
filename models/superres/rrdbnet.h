// Real-ESRGAN's generator RRDBNet (paper §3.5: "Real-ESRGAN ... fine-tuned on our textures"; Wang et al. 2021;
// XPixelGroup/BasicSR basicsr/archs/rrdbnet_arch.py; spec §7.1), with BasicSR's parameter names (conv_first,
// body.<i>.rdb<j>.conv<k>, conv_body, conv_up1, conv_up2, conv_hr, conv_last), so official weight files map one to
// one. A residual dense block is five 3x3 convs with dense concatenation (lrelu 0.2 after the first four), output
// x5 * 0.2 + x; an RRDB is three of them, output * 0.2 + x; the trunk adds conv_body(body(feat)) to feat; two
// nearest x2 + conv + lrelu stages, conv_hr + lrelu, conv_last. x2 and x1 pixel-unshuffle the input by 2 and 4
// first, so the trunk always upsamples x4.
#pragma once
#include <cstdint>
#include <memory>

#include "framework/core/rng.h"
#include "framework/io/config/options.h"
#include "framework/nn/conv2d.h"
#include "framework/nn/module_list.h"
#include "models/pix2pix/image_translator.h"

namespace hf::superres {

inline constexpr const char* kRrdbnetType = "rrdbnet";

struct RrdbnetOptions {
  int64_t scale = 4;        // 1, 2 or 4
  int64_t num_feat = 64;    // nf
  int64_t num_block = 23;   // RRDBs in the trunk
  int64_t num_grow_ch = 32; // gc
};

// The `model: {type: rrdbnet}` keys.
const OptionList<RrdbnetOptions>& rrdbnet_options();

class ResidualDenseBlock : public Module {
 public:
  ResidualDenseBlock(int64_t num_feat, int64_t num_grow_ch, Generator& gen, DType dtype);
  Tensor forward(const Tensor& x) const;

 private:
  int64_t num_feat_;
  std::shared_ptr<Conv2d> conv_[5];
};

class Rrdb : public Module {
 public:
  Rrdb(int64_t num_feat, int64_t num_grow_ch, Generator& gen, DType dtype);
  Tensor forward(const Tensor& x) const;

 private:
  std::shared_ptr<ResidualDenseBlock> rdb_[3];
};

class Rrdbnet : public pix2pix::ImageTranslator {
 public:
  // Convs default-initialised as torch does, then the RDB convs Kaiming-normal x 0.1 with zero biases (BasicSR's
  // default_init_weights), in module order.
  Rrdbnet(int64_t in_channels, int64_t out_channels, const RrdbnetOptions& opt, Generator& gen,
          DType dtype = DType::f32);

  // x [N, in, H, W] (H, W multiples of 4 / scale) -> [N, out, H scale, W scale]; `noise` is unused.
  Tensor forward(const Tensor& x, Generator* noise = nullptr) const override;
  int64_t in_channels() const override { return in_; }
  int64_t out_channels() const override { return out_; }
  int64_t size_multiple() const override { return 4 / opt_.scale; }
  int64_t scale() const override { return opt_.scale; }
  const RrdbnetOptions& options() const { return opt_; }

 private:
  int64_t in_, out_;
  RrdbnetOptions opt_;
  std::shared_ptr<Conv2d> conv_first_, conv_body_, conv_up1_, conv_up2_, conv_hr_, conv_last_;
  std::shared_ptr<ModuleList<Rrdb>> body_;
};

}  // namespace hf::superres
