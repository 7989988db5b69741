// UNetDiscriminatorSN (paper §3.5; spec §7.2; Real-ESRGAN discriminator_arch.py).
#include "models/superres/unet_discriminator.h"

#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/ops/activation.h"
#include "framework/ops/arith.h"
#include "framework/ops/resample.h"

namespace hf::superres {

const OptionList<UnetDiscriminatorOptions>& unet_discriminator_options() {
  static const OptionList<UnetDiscriminatorOptions> list = [] {
    OptionList<UnetDiscriminatorOptions> o;
    o.add("num_feat", &UnetDiscriminatorOptions::num_feat, "channels of conv0 (x2, x4, x8 down the U)").at_least(1);
    o.add("skip_connection", &UnetDiscriminatorOptions::skip_connection, "add the down path's features going up");
    return o;
  }();
  return list;
}

UnetDiscriminatorSN::UnetDiscriminatorSN(int64_t in, const UnetDiscriminatorOptions& opt, Generator& gen,
                                         DType dtype)
    : in_(in), opt_(opt) {
  HF_CHECK(in > 0 && opt.num_feat > 0, "UNetDiscriminatorSN: channels must be positive, got ", in, " and num_feat ",
           opt.num_feat);
  const int64_t f = opt.num_feat;
  struct Spec {
    int64_t in, out, k, stride, pad;
    bool sn;
  };
  const Spec specs[10] = {{in, f, 3, 1, 1, false},        {f, 2 * f, 4, 2, 1, true},     {2 * f, 4 * f, 4, 2, 1, true},
                          {4 * f, 8 * f, 4, 2, 1, true},  {8 * f, 4 * f, 3, 1, 1, true}, {4 * f, 2 * f, 3, 1, 1, true},
                          {2 * f, f, 3, 1, 1, true},      {f, f, 3, 1, 1, true},         {f, f, 3, 1, 1, true},
                          {f, 1, 3, 1, 1, false}};
  for (int k = 0; k < 10; ++k) {
    const Spec& s = specs[k];
    conv_[k] = register_module("conv" + std::to_string(k),
                               std::make_shared<Conv2d>(s.in, s.out, s.k, Conv2dOptions{s.stride, s.pad, !s.sn, s.sn},
                                                        gen, dtype));
  }
}

Tensor UnetDiscriminatorSN::forward(const Tensor& x) const {
  check_shape(x, {-1, in_, -1, -1}, "UNetDiscriminatorSN");
  HF_CHECK(x.size(2) % 8 == 0 && x.size(3) % 8 == 0, "UNetDiscriminatorSN: input ", x.describe(),
           " must have height and width multiples of 8");
  auto act = [&](int k, const Tensor& h) { return leaky_relu(conv_[k]->forward(h), 0.2); };
  auto up = [](const Tensor& h) { return resize_bilinear(h, h.size(2) * 2, h.size(3) * 2); };
  const Tensor x0 = act(0, x), x1 = act(1, x0), x2 = act(2, x1), x3 = act(3, x2);
  Tensor x4 = act(4, up(x3));
  if (opt_.skip_connection) x4 = x4 + x2;
  Tensor x5 = act(5, up(x4));
  if (opt_.skip_connection) x5 = x5 + x1;
  Tensor x6 = act(6, up(x5));
  if (opt_.skip_connection) x6 = x6 + x0;
  return conv_[9]->forward(act(8, act(7, x6)));
}

}  // namespace hf::superres
