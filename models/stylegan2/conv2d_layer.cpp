// Conv2dLayer (paper §3.2; stylegan2-ada-pytorch training/networks.py Conv2dLayer).
#include "models/stylegan2/conv2d_layer.h"

#include <cmath>

#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/nn/init.h"
#include "framework/ops/ops.h"
#include "models/stylegan2/conv2d_resample.h"

namespace hf::stylegan2 {

Conv2dLayer::Conv2dLayer(int64_t in, int64_t out, int64_t k, Activation a, Generator& gen, bool with_bias,
                         int64_t down_, DType dtype)
    : in_channels(in), out_channels(out), kernel(k), down(down_), act(a),
      weight_gain(1.0 / std::sqrt(static_cast<double>(in * k * k))) {
  HF_CHECK(in > 0 && out > 0 && k >= 1 && (down == 1 || down == 2), "Conv2dLayer: channels ", in, " -> ", out,
           ", kernel ", k, ", down ", down);
  weight = Tensor::empty({out, in, k, k}, dtype);
  init::normal_(weight, gen);
  weight = register_parameter("weight", weight);
  if (with_bias) bias = register_parameter("bias", Tensor::zeros({out}, dtype));
  if (down > 1)
    resample_filter = register_buffer("resample_filter", setup_filter({1, 3, 3, 1}, true, false, 1.0, {}, dtype));
}

Tensor Conv2dLayer::forward(const Tensor& x, double gain) const {
  check_shape(x, {-1, in_channels, -1, -1}, "Conv2dLayer");
  Tensor w = weight.dtype() == x.dtype() ? weight : to_dtype(weight, x.dtype());
  w = w * weight_gain;
  const Tensor y = conv2d_resample(x, w, resample_filter, 1, down, kernel / 2);
  return bias_act(y, bias, act, gain);
}

}  // namespace hf::stylegan2
