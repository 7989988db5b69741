// SPADE's multi-scale PatchGAN (paper §3.3; spec §4.3; SPADE models/networks/discriminator.py, normalization.py).
#include "models/pix2pix/patch_discriminator.h"

#include <algorithm>

#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/nn/conv2d.h"
#include "framework/nn/instance_norm2d.h"
#include "framework/ops/activation.h"
#include "framework/ops/pool.h"

namespace hf::pix2pix {

const OptionList<PatchDiscriminatorOptions>& patch_discriminator_options() {
  static const OptionList<PatchDiscriminatorOptions> list = [] {
    OptionList<PatchDiscriminatorOptions> o;
    o.add("num_D", &PatchDiscriminatorOptions::num_D, "scales (each sees the previous one's input halved)")
        .at_least(1)
        .at_most(6);
    o.add("n_layers", &PatchDiscriminatorOptions::n_layers, "conv layers per scale before the logits (n_layers_D)")
        .at_least(1)
        .at_most(8);
    o.add("ndf", &PatchDiscriminatorOptions::ndf, "channels of the first layer (doubling up to 512)").at_least(1);
    o.add_choice("norm", &PatchDiscriminatorOptions::norm, {"spectralinstance", "spectral", "instance", "none"},
                 "norm of the middle layers (SPADE's norm_D)");
    return o;
  }();
  return list;
}

// One PatchGAN scale: children model0 .. model<n_layers>, each torch's nn.Sequential.
class NLayerDiscriminator : public Module {
 public:
  NLayerDiscriminator(int64_t in, const PatchDiscriminatorOptions& opt, Generator& gen, DType dtype) : in_(in) {
    const bool spectral = opt.norm.rfind("spectral", 0) == 0;
    const bool instance = opt.norm == "spectralinstance" || opt.norm == "instance";
    int64_t nf = opt.ndf;
    add_layer(Layer{std::make_shared<Conv2d>(in, nf, 4, Conv2dOptions{2, 2, true, false}, gen, dtype), nullptr, true},
              false);
    for (int64_t n = 1; n < opt.n_layers; ++n) {
      const int64_t prev = nf;
      nf = std::min<int64_t>(nf * 2, 512);
      const int64_t stride = n == opt.n_layers - 1 ? 1 : 2;
      // SPADE removes the conv's bias whenever a norm layer follows; spectral norm alone keeps it.
      auto conv = std::make_shared<Conv2d>(prev, nf, 4, Conv2dOptions{stride, 2, !instance, spectral}, gen, dtype);
      add_layer(Layer{conv, instance ? std::make_shared<InstanceNorm2d>(nf) : nullptr, true}, instance);
    }
    add_layer(Layer{std::make_shared<Conv2d>(nf, 1, 4, Conv2dOptions{1, 2, true, false}, gen, dtype), nullptr, false},
              false);
  }

  std::vector<Tensor> forward(const Tensor& x) const {
    check_shape(x, {-1, in_, -1, -1}, "NLayerDiscriminator");
    std::vector<Tensor> out;
    Tensor h = x;
    for (const Layer& l : layers_) {
      h = l.conv->forward(h);
      if (l.norm) h = l.norm->forward(h);
      if (l.lrelu) h = leaky_relu(h, 0.2);
      out.push_back(h);
    }
    return out;
  }

 private:
  struct Layer {
    std::shared_ptr<Conv2d> conv;
    std::shared_ptr<InstanceNorm2d> norm;
    bool lrelu;
  };
  // model<k> = Sequential(conv, lrelu) or, with a norm, Sequential(Sequential(conv, norm), lrelu).
  void add_layer(Layer l, bool nested) {
    auto seq = register_module("model" + std::to_string(layers_.size()), std::make_shared<Module>());
    if (nested) {
      auto inner = seq->register_module("0", std::make_shared<Module>());
      inner->register_module("0", l.conv);
      inner->register_module("1", l.norm);
    } else {
      seq->register_module("0", l.conv);
    }
    layers_.push_back(std::move(l));
  }

  int64_t in_;
  std::vector<Layer> layers_;
};

MultiscaleDiscriminator::MultiscaleDiscriminator(int64_t in, const PatchDiscriminatorOptions& opt, Generator& gen,
                                                 DType dtype)
    : in_(in), opt_(opt) {
  HF_CHECK(in > 0 && opt.num_D >= 1 && opt.n_layers >= 1 && opt.ndf >= 1,
           "MultiscaleDiscriminator: in_channels, num_D, n_layers and ndf must be positive, got ", in, ", ", opt.num_D,
           ", ", opt.n_layers, ", ", opt.ndf);
  for (int64_t i = 0; i < opt.num_D; ++i)
    scales_.push_back(register_module("discriminator_" + std::to_string(i),
                                      std::make_shared<NLayerDiscriminator>(in, opt, gen, dtype)));
}

DiscriminatorOutputs MultiscaleDiscriminator::forward(const Tensor& x) const {
  check_shape(x, {-1, in_, -1, -1}, "MultiscaleDiscriminator");
  DiscriminatorOutputs out;
  Tensor h = x;
  for (size_t i = 0; i < scales_.size(); ++i) {
    out.push_back(scales_[i]->forward(h));
    if (i + 1 < scales_.size()) h = avg_pool2d(h, 3, 2, 1, /*count_include_pad=*/false);
  }
  return out;
}

}  // namespace hf::pix2pix
