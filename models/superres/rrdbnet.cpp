// RRDBNet (paper §3.5; spec §7.1; BasicSR rrdbnet_arch.py).
#include "models/superres/rrdbnet.h"

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/nn/init.h"
#include "framework/ops/activation.h"
#include "framework/ops/arith.h"
#include "framework/ops/concat.h"
#include "framework/ops/resample.h"

namespace hf::superres {

const OptionList<RrdbnetOptions>& rrdbnet_options() {
  static const OptionList<RrdbnetOptions> list = [] {
    OptionList<RrdbnetOptions> o;
    o.add("scale", &RrdbnetOptions::scale, "upscaling factor: 4, 2 (pixel-unshuffle by 2 first) or 1 (by 4)")
        .at_least(1)
        .at_most(4);
    o.add("num_feat", &RrdbnetOptions::num_feat, "nf: channels of the trunk").at_least(1);
    o.add("num_block", &RrdbnetOptions::num_block, "RRDBs in the trunk (23 in Real-ESRGAN x4plus)").at_least(1);
    o.add("num_grow_ch", &RrdbnetOptions::num_grow_ch, "gc: channels each dense conv adds").at_least(1);
    return o;
  }();
  return list;
}

namespace {

std::shared_ptr<Conv2d> conv3(Module& m, const std::string& name, int64_t in, int64_t out, Generator& gen,
                              DType dtype) {
  return m.register_module(name, std::make_shared<Conv2d>(in, out, 3, Conv2dOptions{1, 1, true, false}, gen, dtype));
}

}  // namespace

ResidualDenseBlock::ResidualDenseBlock(int64_t nf, int64_t gc, Generator& gen, DType dtype) : num_feat_(nf) {
  NoGradGuard ng;  // the in-place scaling of the initial weights
  for (int k = 0; k < 5; ++k) {
    conv_[k] = conv3(*this, "conv" + std::to_string(k + 1), nf + k * gc, k == 4 ? nf : gc, gen, dtype);
    init::kaiming_normal_(conv_[k]->weight, gen);
    conv_[k]->weight.mul_(0.1);
    init::zeros_(conv_[k]->bias);
  }
}

Tensor ResidualDenseBlock::forward(const Tensor& x) const {
  check_shape(x, {-1, num_feat_, -1, -1}, "ResidualDenseBlock");
  Tensors feats{x};
  for (int k = 0; k < 4; ++k) feats.push_back(conv_[k]->forward(concat(feats, 1), ConvActivation::leaky_relu(0.2)));
  return conv_[4]->forward(concat(feats, 1)) * 0.2 + x;
}

Rrdb::Rrdb(int64_t nf, int64_t gc, Generator& gen, DType dtype) {
  for (int j = 0; j < 3; ++j)
    rdb_[j] = register_module("rdb" + std::to_string(j + 1), std::make_shared<ResidualDenseBlock>(nf, gc, gen, dtype));
}

Tensor Rrdb::forward(const Tensor& x) const {
  Tensor out = x;
  for (const auto& r : rdb_) out = r->forward(out);
  return out * 0.2 + x;
}

Rrdbnet::Rrdbnet(int64_t in, int64_t out, const RrdbnetOptions& opt, Generator& gen, DType dtype)
    : in_(in), out_(out), opt_(opt) {
  HF_CHECK(in > 0 && out > 0, "RRDBNet: channels must be positive, got ", in, " -> ", out);
  HF_CHECK(opt.scale == 1 || opt.scale == 2 || opt.scale == 4, "RRDBNet: scale must be 1, 2 or 4, got ", opt.scale);
  HF_CHECK(opt.num_feat > 0 && opt.num_block > 0 && opt.num_grow_ch > 0,
           "RRDBNet: num_feat, num_block and num_grow_ch must be positive");
  const int64_t unshuffle = 4 / opt.scale, nf = opt.num_feat;
  conv_first_ = conv3(*this, "conv_first", in * unshuffle * unshuffle, nf, gen, dtype);
  body_ = register_module("body", std::make_shared<ModuleList<Rrdb>>());
  for (int64_t b = 0; b < opt.num_block; ++b) body_->append(std::make_shared<Rrdb>(nf, opt.num_grow_ch, gen, dtype));
  conv_body_ = conv3(*this, "conv_body", nf, nf, gen, dtype);
  conv_up1_ = conv3(*this, "conv_up1", nf, nf, gen, dtype);
  conv_up2_ = conv3(*this, "conv_up2", nf, nf, gen, dtype);
  conv_hr_ = conv3(*this, "conv_hr", nf, nf, gen, dtype);
  conv_last_ = conv3(*this, "conv_last", nf, out, gen, dtype);
}

Tensor Rrdbnet::forward(const Tensor& x, Generator*) const {
  check_shape(x, {-1, in_, -1, -1}, "RRDBNet");
  const int64_t m = size_multiple();
  HF_CHECK(x.size(2) % m == 0 && x.size(3) % m == 0, "RRDBNet: input ", x.describe(), " at scale ", opt_.scale,
           " must have height and width multiples of ", m);
  Tensor feat = conv_first_->forward(m > 1 ? pixel_unshuffle(x, m) : x);
  Tensor body = feat;
  for (const auto& b : *body_) body = b->forward(body);
  feat = feat + conv_body_->forward(body);
  body = Tensor();
  // One op a statement from here: each 4x-resolution activation is dropped as soon as the next exists, so
  // inference holds two of them at a time, not three or four (the graph keeps what training needs anyway).
  for (const auto& conv : {conv_up1_, conv_up2_}) {
    feat = resize_nearest(feat, feat.size(2) * 2, feat.size(3) * 2);
    feat = conv->forward(feat, ConvActivation::leaky_relu(0.2));
  }
  feat = conv_hr_->forward(feat, ConvActivation::leaky_relu(0.2));
  return conv_last_->forward(feat);
}

}  // namespace hf::superres
