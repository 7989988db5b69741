// pix2pix's U-Net (paper §3.3; spec §4.2; models/networks.py UnetSkipConnectionBlock).
#include "models/pix2pix/unet.h"

#include <algorithm>

#include "framework/core/error.h"
#include "framework/nn/batch_norm2d.h"
#include "framework/nn/check_shape.h"
#include "framework/nn/conv2d.h"
#include "framework/nn/conv_transpose2d.h"
#include "framework/nn/init.h"
#include "framework/nn/instance_norm2d.h"
#include "framework/ops/activation.h"
#include "framework/ops/concat.h"
#include "framework/ops/dropout.h"

namespace hf::pix2pix {

const OptionList<UnetOptions>& unet_options() {
  static const OptionList<UnetOptions> list = [] {
    OptionList<UnetOptions> o;
    o.add("depth", &UnetOptions::depth, "down-sampling levels (pix2pix num_downs: 8 for unet_256, 7 for unet_128)")
        .at_least(2)
        .at_most(12);
    o.add("ngf", &UnetOptions::ngf, "channels of the outermost level (x min(2^level, 8) below)").at_least(1);
    o.add_choice("norm", &UnetOptions::norm, {"batch", "instance", "none"}, "normalisation after the convolutions");
    o.add("dropout", &UnetOptions::dropout, "dropout 0.5 in the decoder levels next to the innermost (training only)");
    o.add("init_gain", &UnetOptions::init_gain, "std of the N(0, gain) initial weights").above(0);
    return o;
  }();
  return list;
}

namespace {

// The norm layer a level uses (null for none), registered under `name` of `seq`.
std::shared_ptr<Module> make_norm(Module& seq, const std::string& name, const std::string& norm, int64_t channels,
                                  DType dtype) {
  if (norm == "batch") return seq.register_module(name, std::make_shared<BatchNorm2d>(channels, 1e-5, 0.1, dtype));
  if (norm == "instance") return seq.register_module(name, std::make_shared<InstanceNorm2d>(channels));
  HF_CHECK(norm == "none", "UnetGenerator: norm must be batch, instance or none, got '", norm, "'");
  return nullptr;
}

Tensor apply_norm(const std::shared_ptr<Module>& norm, const Tensor& x) {
  if (!norm) return x;
  if (auto* b = dynamic_cast<BatchNorm2d*>(norm.get())) return b->forward(x);
  return static_cast<InstanceNorm2d&>(*norm).forward(x);
}

}  // namespace

// One UnetSkipConnectionBlock: its layers live in the child "model" (torch's nn.Sequential) under the indices
// torch gives them (activations and dropout take an index but hold nothing).
class UnetBlock : public Module {
 public:
  UnetBlock(int64_t outer, int64_t inner, int64_t input, std::shared_ptr<UnetBlock> sub, bool outermost,
            bool dropout, const std::string& norm, Generator& gen, DType dtype)
      : outer_(outer), input_(input), outermost_(outermost), innermost_(!sub), dropout_(dropout), sub_(std::move(sub)) {
    auto seq = register_module("model", std::make_shared<Module>());
    const bool bias = norm != "batch";
    int64_t i = 0;
    if (!outermost_) ++i;  // LeakyReLU
    down_ = seq->register_module(std::to_string(i++), std::make_shared<Conv2d>(
                                                          input, inner, 4, Conv2dOptions{2, 1, bias, false}, gen, dtype));
    if (!outermost_ && !innermost_) down_norm_ = make_norm(*seq, std::to_string(i++), norm, inner, dtype);
    if (sub_) seq->register_module(std::to_string(i++), sub_);
    ++i;  // ReLU
    const int64_t up_in = innermost_ ? inner : inner * 2;
    up_ = seq->register_module(std::to_string(i++), std::make_shared<ConvTranspose2d>(up_in, outer, 4, 2, 1,
                                                                                      outermost_ || bias, gen, dtype));
    if (!outermost_) up_norm_ = make_norm(*seq, std::to_string(i++), norm, outer, dtype);
  }

  Tensor forward(const Tensor& x, Generator* noise) const {
    check_shape(x, {-1, input_, -1, -1}, outermost_ ? "UnetBlock (outermost)" : "UnetBlock");
    Tensor h = outermost_ ? x : leaky_relu(x, 0.2);
    h = apply_norm(down_norm_, down_->forward(h));
    if (sub_) h = sub_->forward(h, noise);
    h = up_->forward(relu(h));
    if (outermost_) return tanh(h);
    h = apply_norm(up_norm_, h);
    if (dropout_ && is_training()) {
      HF_CHECK(noise, "UnetGenerator: dropout in training mode needs a random stream");
      h = hf::dropout(h, 0.5, true, *noise);
    }
    return concat({x, h}, 1);
  }

 private:
  int64_t outer_, input_;
  bool outermost_, innermost_, dropout_;
  std::shared_ptr<UnetBlock> sub_;
  std::shared_ptr<Conv2d> down_;
  std::shared_ptr<ConvTranspose2d> up_;
  std::shared_ptr<Module> down_norm_, up_norm_;
};

namespace {

// pix2pix's init_weights('normal', gain) + BatchNorm2d weight ~ N(1, gain), bias 0, in registration order.
void init_pix2pix(Module& m, double gain, Generator& gen) {
  for (auto& [name, p] : m.named_parameters()) {
    Tensor t = p;
    const bool is_bias = name.size() >= 4 && name.compare(name.size() - 4, 4, "bias") == 0;
    if (is_bias) init::zeros_(t);
    else if (t.dim() == 1) init::normal_(t, gen, 1.0, gain);  // a batch-norm scale
    else init::normal_(t, gen, 0.0, gain);
  }
}

}  // namespace

UnetGenerator::UnetGenerator(int64_t in, int64_t out, const UnetOptions& opt, Generator& gen, DType dtype)
    : in_(in), out_(out), opt_(opt) {
  HF_CHECK(in > 0 && out > 0, "UnetGenerator: channels must be positive, got ", in, " -> ", out);
  HF_CHECK(opt.depth >= 2 && opt.ngf >= 1, "UnetGenerator: depth must be >= 2 and ngf >= 1, got ", opt.depth, " and ",
           opt.ngf);
  auto inner = [&](int64_t level) { return opt.ngf * (int64_t{1} << std::min<int64_t>(level, 3)); };
  std::shared_ptr<UnetBlock> block;
  for (int64_t level = opt.depth - 1; level >= 1; --level) {
    const bool dropout = opt.dropout && level >= 4 && level < opt.depth - 1;
    block = std::make_shared<UnetBlock>(inner(level - 1), inner(level), inner(level - 1), block, false, dropout,
                                        opt.norm, gen, dtype);
  }
  model_ = register_module("model", std::make_shared<UnetBlock>(out, inner(0), in, block, true, false, opt.norm,
                                                                gen, dtype));
  init_pix2pix(*this, opt.init_gain, gen);
}

Tensor UnetGenerator::forward(const Tensor& x, Generator* noise) const {
  check_shape(x, {-1, in_, -1, -1}, "UnetGenerator");
  const int64_t m = size_multiple();
  HF_CHECK(x.size(2) % m == 0 && x.size(3) % m == 0, "UnetGenerator: input ", x.describe(),
           " must have height and width multiples of 2^depth = ", m);
  return model_->forward(x, noise);
}

}  // namespace hf::pix2pix
