// SynthesisLayer and ToRGBLayer (paper §3.2; stylegan2-ada-pytorch training/networks.py).
#include "models/stylegan2/synthesis_layer.h"

#include <cmath>

#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/nn/init.h"
#include "framework/ops/ops.h"
#include "models/stylegan2/modulated_conv.h"

namespace hf::stylegan2 {

namespace {

Tensor randn_param(const Shape& shape, Generator& gen, DType dtype) {
  Tensor t = Tensor::empty(shape, dtype);
  init::normal_(t, gen);
  return t;
}

}  // namespace

SynthesisLayer::SynthesisLayer(int64_t in, int64_t out, int64_t w_dim, int64_t res, int64_t up_, Generator& gen,
                               DType dtype)
    : in_channels(in), out_channels(out), resolution(res), up(up_) {
  HF_CHECK(in > 0 && out > 0 && res >= 4 && (up == 1 || up == 2), "SynthesisLayer: channels ", in, " -> ", out,
           ", resolution ", res, ", up ", up);
  affine = register_module("affine", std::make_shared<FullyConnectedLayer>(
                                         w_dim, in, Activation::linear, gen,
                                         EqualizedLinearOptions{.bias = true, .lr_multiplier = 1.0, .bias_init = 1.0},
                                         dtype));
  weight = register_parameter("weight", randn_param({out, in, 3, 3}, gen, dtype));
  noise_const = register_buffer("noise_const", randn_param({res, res}, gen, dtype));
  noise_strength = register_parameter("noise_strength", Tensor::zeros({1}, dtype));
  bias = register_parameter("bias", Tensor::zeros({out}, dtype));
  resample_filter = register_buffer("resample_filter", setup_filter({1, 3, 3, 1}, true, false, 1.0, {}, dtype));
}

Tensor SynthesisLayer::forward(const Tensor& x, const Tensor& w, const Noise& noise, double gain) const {
  const int64_t R = resolution;
  check_shape(x, {-1, in_channels, R / up, R / up}, "SynthesisLayer");
  const int64_t N = x.size(0);
  const Tensor styles = affine->forward(w);
  Tensor n;
  if (noise.mode == NoiseMode::random) {
    HF_CHECK(noise.gen != nullptr, "SynthesisLayer: random noise needs a generator");
    n = Tensor::randn({N, 1, R, R}, *noise.gen, x.dtype()) * noise_strength;
  } else if (noise.mode == NoiseMode::constant) {
    n = reshape(noise_const, {1, 1, R, R}) * noise_strength;
  }
  const Tensor y = modulated_conv2d(x, weight, styles, n, true, resample_filter, up, 1);
  return bias_act(y, bias, Activation::lrelu, gain);
}

ToRGBLayer::ToRGBLayer(int64_t in, int64_t out, int64_t w_dim, Generator& gen, DType dtype)
    : in_channels(in), out_channels(out), weight_gain(1.0 / std::sqrt(static_cast<double>(in))) {
  affine = register_module("affine", std::make_shared<FullyConnectedLayer>(
                                         w_dim, in, Activation::linear, gen,
                                         EqualizedLinearOptions{.bias = true, .lr_multiplier = 1.0, .bias_init = 1.0},
                                         dtype));
  weight = register_parameter("weight", randn_param({out, in, 1, 1}, gen, dtype));
  bias = register_parameter("bias", Tensor::zeros({out}, dtype));
}

Tensor ToRGBLayer::forward(const Tensor& x, const Tensor& w) const {
  check_shape(x, {-1, in_channels, -1, -1}, "ToRGBLayer");
  const Tensor styles = affine->forward(w) * weight_gain;
  return bias_act(modulated_conv2d(x, weight, styles, Tensor(), false), bias, Activation::linear);
}

}  // namespace hf::stylegan2
