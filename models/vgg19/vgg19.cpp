// VGG19's features up to conv5_4 (paper §3.5; spec §7.2; torchvision.models.vgg19, BasicSR's VGGFeatureExtractor).
#include "models/vgg19/vgg19.h"

#include <algorithm>

#include "framework/core/error.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/nn/check_shape.h"
#include "framework/ops/activation.h"
#include "framework/ops/pool.h"

namespace hf::vgg19 {

namespace {

// Convs a block (configuration E) and each block's width over block 1's.
constexpr int kBlockConvs[5] = {2, 2, 4, 4, 4};
constexpr int kBlockWidth[5] = {1, 2, 4, 8, 8};

}  // namespace

const std::vector<VggLayer>& conv_layers() {
  static const std::vector<VggLayer> layers = [] {
    std::vector<VggLayer> v;
    int64_t index = 0;  // torchvision's features: conv, ReLU per conv, a MaxPool after each block
    for (int b = 0; b < 5; ++b) {
      for (int k = 0; k < kBlockConvs[b]; ++k, index += 2)
        v.push_back({"conv" + std::to_string(b + 1) + "_" + std::to_string(k + 1), index});
      ++index;
    }
    return v;
  }();
  return layers;
}

Vgg19Features::Vgg19Features(int64_t width, Generator& gen, DType dtype) : width_(width) {
  HF_CHECK(width > 0, "VGG19: width must be positive, got ", width);
  auto features = register_module("features", std::make_shared<Module>());
  int64_t in = 3;
  size_t l = 0;
  for (int b = 0; b < 5; ++b) {
    for (int k = 0; k < kBlockConvs[b]; ++k, ++l) {
      const int64_t out = width * kBlockWidth[b];
      convs_.push_back(features->register_module(
          std::to_string(conv_layers()[l].index),
          std::make_shared<Conv2d>(in, out, 3, Conv2dOptions{1, 1, true, false}, gen, dtype)));
      in = out;
    }
  }
}

std::vector<Tensor> Vgg19Features::forward(const Tensor& x, const std::vector<std::string>& layers) const {
  check_shape(x, {-1, 3, -1, -1}, "VGG19");
  const std::vector<VggLayer>& all = conv_layers();
  std::vector<size_t> want;
  for (const std::string& name : layers) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const VggLayer& v) { return v.name == name; });
    HF_CHECK(it != all.end(), "VGG19: no layer '", name, "' (conv1_1 ... conv5_4)");
    want.push_back(static_cast<size_t>(it - all.begin()));
  }
  HF_CHECK(!want.empty(), "VGG19: no layers asked for");
  const size_t deepest = *std::max_element(want.begin(), want.end());
  const int64_t pools = all[deepest].name[4] - '1', need = int64_t{1} << pools;
  HF_CHECK(x.size(2) >= need && x.size(3) >= need, "VGG19: input ", x.describe(), " is too small for ",
           all[deepest].name, " (", pools, " max pools need sides of at least ", need, ")");
  std::vector<Tensor> out(want.size());
  Tensor h = x;
  for (size_t l = 0; l <= deepest; ++l) {
    if (l > 0 && all[l].index != all[l - 1].index + 2) h = max_pool2d(h, 2, 2);  // a block starts
    h = convs_[l]->forward(h);
    for (size_t i = 0; i < want.size(); ++i)
      if (want[i] == l) out[i] = h;
    if (l < deepest) h = relu(h);
  }
  return out;
}

LoadedVgg19 load_vgg19(const std::filesystem::path& file) {
  const io::Checkpoint ck = io::load_checkpoint(file);
  HF_CHECK(ck.model_type == kModelType, "checkpoint ", file.string(), " holds a '", ck.model_type,
           "' model, not VGG19 (model type ", kModelType,
           "; scripts/convert_weights.py --kind vgg19 makes one from torchvision's vgg19-dcbb9e9d.pth)");
  const auto first = std::find_if(ck.model.parameters.begin(), ck.model.parameters.end(),
                                  [](const auto& p) { return p.first == "features.0.weight"; });
  HF_CHECK(first != ck.model.parameters.end() && first->second.dim() == 4, "checkpoint ", file.string(),
           ": no 4-d features.0.weight (conv1_1), so not torchvision's VGG19 layout");
  LoadedVgg19 out;
  Generator unused(0, 0);  // every weight is replaced by the file's
  out.net = std::make_shared<Vgg19Features>(first->second.size(0), unused);
  io::restore_module(file, "model", ck.model, *out.net);
  out.net->eval();
  out.net->requires_grad_(false);
  out.source = file.string();
  out.params_sha256 = io::tensors_sha256(ck.model.parameters);
  return out;
}

}  // namespace hf::vgg19
