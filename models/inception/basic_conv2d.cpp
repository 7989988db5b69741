#include "models/inception/basic_conv2d.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/ops/activation.h"
#include "framework/ops/conv.h"
#include "framework/ops/shape.h"

namespace hf::inception {

KernelConv::KernelConv(int64_t in, int64_t out, std::array<int64_t, 2> k, int64_t stride, std::array<int64_t, 2> pad,
                       DType dtype)
    : in_channels(in), out_channels(out), kernel(k) {
  HF_CHECK(in > 0 && out > 0 && k[0] > 0 && k[1] > 0 && stride > 0 && pad[0] >= 0 && pad[1] >= 0,
           "BasicConv2d: channels, kernel and stride must be positive and padding >= 0");
  weight = register_parameter("weight", Tensor::zeros({out, in, k[0], k[1]}, dtype));
  geometry.stride_h = geometry.stride_w = stride;
  geometry.pad_h = pad[0];
  geometry.pad_w = pad[1];
}

std::string KernelConv::describe() const {
  std::ostringstream os;
  os << "BasicConv2d(" << in_channels << " -> " << out_channels << ", k" << kernel[0] << "x" << kernel[1] << " s"
     << geometry.stride_h << " p" << geometry.pad_h << "x" << geometry.pad_w << ")";
  return os.str();
}

Tensor KernelConv::forward(const Tensor& x) const {
  check_shape(x, {-1, in_channels, -1, -1}, describe());
  return conv2d(x, weight, Tensor(), geometry);
}

BasicConv2d::BasicConv2d(int64_t in, int64_t out, std::array<int64_t, 2> kernel, int64_t stride,
                         std::array<int64_t, 2> padding, DType dtype) {
  conv = register_module("conv", std::make_shared<KernelConv>(in, out, kernel, stride, padding, dtype));
  bn = register_module("bn", std::make_shared<BatchNorm2d>(out, 1e-3, 0.1, dtype));
  bn->eval();
}

Tensor BasicConv2d::forward(const Tensor& x) const {
  check_shape(x, {-1, conv->in_channels, -1, -1}, conv->describe());
  const int64_t out = conv->out_channels;
  const int64_t per = conv->weight.numel() / out;
  // The fold in float64, then the input's dtype.
  const std::vector<double> g = bn->weight.to_double_vector(), b = bn->bias.to_double_vector(),
                            m = bn->running_mean.to_double_vector(), v = bn->running_var.to_double_vector();
  const std::vector<double> w = conv->weight.to_double_vector();
  std::vector<double> fw(w.size()), fb(static_cast<size_t>(out));
  for (int64_t o = 0; o < out; ++o) {
    const double s = g[o] / std::sqrt(v[o] + bn->eps);
    for (int64_t i = 0; i < per; ++i) fw[o * per + i] = w[o * per + i] * s;
    fb[o] = b[o] - m[o] * s;
  }
  const Tensor weight = to_dtype(Tensor::from_vector<double>(fw, conv->weight.shape()), x.dtype());
  const Tensor bias = to_dtype(Tensor::from_vector<double>(fb, {out}), x.dtype());
  return relu(conv2d(x, weight, bias, conv->geometry));
}

}  // namespace hf::inception
