// SRVGGNetCompact (paper §3.5's upscaler, compact variant; Real-ESRGAN srvgg_arch.py).
#include "models/superres/srvgg.h"

#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/ops/activation.h"
#include "framework/ops/arith.h"
#include "framework/ops/resample.h"
#include "framework/ops/shape.h"

namespace hf::superres {

const OptionList<SrvggOptions>& srvgg_options() {
  static const OptionList<SrvggOptions> list = [] {
    OptionList<SrvggOptions> o;
    o.add("scale", &SrvggOptions::scale, "upscaling factor (Real-ESRGAN's upscale)").at_least(1).at_most(8);
    o.add("num_feat", &SrvggOptions::num_feat, "channels of the body").at_least(1);
    o.add("num_conv", &SrvggOptions::num_conv, "3x3 convs between the first and the last").at_least(0);
    o.add_choice("act_type", &SrvggOptions::act_type, {"prelu", "relu", "leakyrelu"},
                 "activation after every conv but the last");
    return o;
  }();
  return list;
}

Prelu::Prelu(int64_t channels, DType dtype)
    : weight(register_parameter("weight", Tensor::full({channels}, 0.25, dtype))) {}

Tensor Prelu::forward(const Tensor& x) const { return prelu(x, weight); }

SrvggNetCompact::SrvggNetCompact(int64_t in, int64_t out, const SrvggOptions& opt, Generator& gen, DType dtype)
    : in_(in), out_(out), opt_(opt) {
  HF_CHECK(in > 0 && out > 0, "SRVGGNetCompact: channels must be positive, got ", in, " -> ", out);
  HF_CHECK(opt.scale >= 1 && opt.num_feat > 0 && opt.num_conv >= 0,
           "SRVGGNetCompact: scale and num_feat must be positive, num_conv >= 0");
  HF_CHECK(opt.act_type == "prelu" || opt.act_type == "relu" || opt.act_type == "leakyrelu",
           "SRVGGNetCompact: act_type must be prelu, relu or leakyrelu, got '", opt.act_type, "'");
  auto body = register_module("body", std::make_shared<Module>());
  int64_t i = 0;
  for (int64_t k = 0; k <= opt.num_conv + 1; ++k) {
    const bool last = k == opt.num_conv + 1;
    convs_.push_back(body->register_module(
        std::to_string(i++), std::make_shared<Conv2d>(k == 0 ? in : opt.num_feat,
                                                      last ? out * opt.scale * opt.scale : opt.num_feat, 3,
                                                      Conv2dOptions{1, 1, true, false}, gen, dtype)));
    if (last) break;
    if (opt.act_type == "prelu")
      prelus_.push_back(body->register_module(std::to_string(i), std::make_shared<Prelu>(opt.num_feat, dtype)));
    ++i;
  }
}

ConvActivation SrvggNetCompact::activation(size_t i, DType dtype) const {
  if (opt_.act_type == "prelu") return ConvActivation::prelu(to_dtype(prelus_[i]->weight, dtype));
  return ConvActivation::leaky_relu(opt_.act_type == "relu" ? 0.0 : 0.1);
}

Tensor SrvggNetCompact::forward(const Tensor& x, Generator*) const {
  check_shape(x, {-1, in_, -1, -1}, "SRVGGNetCompact");
  Tensor h = x;
  for (size_t k = 0; k + 1 < convs_.size(); ++k) h = convs_[k]->forward(h, activation(k, h.dtype()));
  h = pixel_shuffle(convs_.back()->forward(h), opt_.scale);
  return h + resize_nearest(x, x.size(2) * opt_.scale, x.size(3) * opt_.scale);
}

}  // namespace hf::superres
