// BasicSR's PerceptualLoss on VGG19 (paper §3.5; spec §7.2).
#include "models/vgg19/perceptual_loss.h"

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/ops/arith.h"
#include "framework/ops/concat.h"
#include "framework/ops/shape.h"
#include "losses/reconstruction.h"

namespace hf::vgg19 {

const std::vector<std::pair<std::string, double>>& real_esrgan_layer_weights() {
  static const std::vector<std::pair<std::string, double>> w = {
      {"conv1_2", 0.1}, {"conv2_2", 0.1}, {"conv3_4", 1.0}, {"conv4_4", 1.0}, {"conv5_4", 1.0}};
  return w;
}

PerceptualLoss::PerceptualLoss(std::shared_ptr<Vgg19Features> vgg,
                               std::vector<std::pair<std::string, double>> layer_weights)
    : vgg_(std::move(vgg)) {
  HF_CHECK(vgg_ != nullptr, "perceptual loss: no VGG19");
  HF_CHECK(!layer_weights.empty(), "perceptual loss: no layers");
  vgg_->eval();
  vgg_->requires_grad_(false);
  for (auto& [name, w] : layer_weights) {
    layers_.push_back(name);
    weights_.push_back(w);
  }
}

Tensor PerceptualLoss::features_input(const Tensor& x) const {
  HF_CHECK(x.dim() == 4 && (x.size(1) == 1 || x.size(1) == 3), "perceptual loss: input ", x.describe(),
           " should be [N, 1 or 3, H, W]");
  const Tensor rgb = x.size(1) == 3 ? x : concat({x, x, x}, 1);
  // ImageNet's statistics, as torchvision's VGG weights expect (BasicSR's use_input_norm: float32 buffers).
  const Tensor mean = Tensor::from_vector<float>({0.485f, 0.456f, 0.406f}, {1, 3, 1, 1});
  const Tensor std = Tensor::from_vector<float>({0.229f, 0.224f, 0.225f}, {1, 3, 1, 1});
  return (rgb - to_dtype(mean, x.dtype())) / to_dtype(std, x.dtype());
}

Tensor PerceptualLoss::operator()(const Tensor& output, const Tensor& target) const {
  HF_CHECK(output.shape() == target.shape(), "perceptual loss: output ", output.describe(), " and target ",
           target.describe(), " differ in shape");
  const std::vector<Tensor> fo = vgg_->forward(features_input(output), layers_);
  std::vector<Tensor> ft;
  {
    NoGradGuard ng;  // BasicSR: the target's features of gt.detach()
    ft = vgg_->forward(features_input(target.detach()), layers_);
  }
  Tensor loss;
  for (size_t k = 0; k < layers_.size(); ++k) {
    const Tensor term = losses::l1_loss(fo[k], ft[k]) * weights_[k];
    loss = loss.defined() ? loss + term : term;
  }
  return loss;
}

}  // namespace hf::vgg19
