// BasicSR's PerceptualLoss as Real-ESRGAN trains with it (paper §3.5; spec §7.2; basicsr/losses/basic_loss.py,
// options/finetune_realesrgan_x4plus_pairdata.yml): VGG19 features before ReLU of the output and of the target,
// both normalised by ImageNet's mean and std first (use_input_norm, range_norm off: values in [0, 1]), the L1
// distance (mean) per layer, summed with the layer weights conv1_2 0.1, conv2_2 0.1, conv3_4 1, conv4_4 1,
// conv5_4 1 (the perceptual weight, 1.0 in Real-ESRGAN, is the caller's; no style term). The VGG is frozen: the
// gradient reaches the output through it, and the target's features are computed without a graph. A 1-channel
// map is given to VGG as grey RGB (VGG takes 3 channels).
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/tensor.h"
#include "models/vgg19/vgg19.h"

namespace hf::vgg19 {

// Real-ESRGAN's layer_weights.
const std::vector<std::pair<std::string, double>>& real_esrgan_layer_weights();

class PerceptualLoss {
 public:
  explicit PerceptualLoss(std::shared_ptr<Vgg19Features> vgg,
                          std::vector<std::pair<std::string, double>> layer_weights = real_esrgan_layer_weights());

  // output, target [N, 1 or 3, H, W] (the same shape; H, W >= 16) -> the scalar sum_k w_k |phi_k(output) -
  // phi_k(target)|_1.
  Tensor operator()(const Tensor& output, const Tensor& target) const;

 private:
  Tensor features_input(const Tensor& x) const;  // grey to RGB, then ImageNet normalisation

  std::shared_ptr<Vgg19Features> vgg_;
  std::vector<std::string> layers_;
  std::vector<double> weights_;
};

}  // namespace hf::vgg19
