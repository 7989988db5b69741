// VGG19's convolutional trunk (Simonyan & Zisserman 2015, configuration E; torchvision.models.vgg19's `features`)
// up to conv5_4: the feature extractor of Real-ESRGAN's perceptual loss (paper §3.5; spec §7.2; BasicSR's
// basicsr/archs/vgg_arch.py VGGFeatureExtractor). Five blocks of 3x3 convs (2, 2, 4, 4, 4; padding 1, ReLU after
// each) with a 2x2 max pool between blocks. Parameter names are torchvision's ("features.0.weight" ...
// "features.34.bias"), so torchvision's vgg19-dcbb9e9d.pth, converted by scripts/convert_weights.py --kind vgg19,
// loads unchanged. Used frozen (the perceptual term's gradient flows through it into G, never into it).
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/rng.h"
#include "framework/nn/conv2d.h"
#include "framework/nn/module.h"

namespace hf::vgg19 {

inline constexpr const char* kModelType = "vgg19";
inline constexpr int64_t kWidth = 64;  // torchvision's: channels of block 1 (blocks 2-5: 2, 4, 8, 8 times that)

// A conv layer by BasicSR's name ("conv3_4") and its index in torchvision's `features`.
struct VggLayer {
  std::string name;
  int64_t index;
};
// The 16 conv layers in order, conv1_1 (features.0) to conv5_4 (features.34).
const std::vector<VggLayer>& conv_layers();

class Vgg19Features : public Module {
 public:
  // `width`: torchvision's 64; the tests' fixtures use a narrower trunk of the same layout.
  Vgg19Features(int64_t width, Generator& gen, DType dtype = DType::f32);

  // x [N, 3, H, W] (normalised as the weights expect; H, W >= 2^(blocks the layers need - 1)) -> the outputs of the
  // named conv layers before their ReLU (BasicSR's "conv3_4" keys), in `layers`' order. Runs only as deep as the
  // deepest of them.
  std::vector<Tensor> forward(const Tensor& x, const std::vector<std::string>& layers) const;
  int64_t width() const { return width_; }

 private:
  int64_t width_;
  std::vector<std::shared_ptr<Conv2d>> convs_;  // conv_layers() order, registered under features.<index>
};

// The converted torchvision weights (model type vgg19), frozen and in eval mode; the width comes from the file.
// Errors name the file and what is wrong with it.
struct LoadedVgg19 {
  std::shared_ptr<Vgg19Features> net;
  std::string source;
  std::string params_sha256;  // of the parameters, as `info` prints it for a checkpoint
};
LoadedVgg19 load_vgg19(const std::filesystem::path& file);

}  // namespace hf::vgg19
