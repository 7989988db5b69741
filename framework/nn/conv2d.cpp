#include "framework/nn/conv2d.h"

#include <cmath>
#include <sstream>

#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/nn/init.h"
#include "framework/ops/conv.h"
#include "framework/ops/shape.h"

namespace hf {

namespace {

void check_sizes(const char* layer, int64_t in, int64_t out, int64_t kernel) {
  HF_CHECK(in > 0 && out > 0 && kernel > 0, layer, ": channels and kernel must be positive, got ", in, " -> ", out,
           ", kernel ", kernel);
}

// torch's reset_parameters: U(-1/sqrt(fan_in), ...) on the bias.
Tensor init_bias(int64_t n, int64_t fan_in, Generator& gen, DType dtype) {
  Tensor b = Tensor::empty({n}, dtype);
  init::fan_in_uniform_(b, gen, fan_in);
  return b;
}

Tensor cast(const Tensor& t, DType dtype) { return t.defined() ? to_dtype(t, dtype) : t; }

}  // namespace

Conv2d::Conv2d(int64_t in, int64_t out, int64_t k, Conv2dOptions opt, Generator& gen, DType dtype)
    : in_channels(in), out_channels(out), kernel(k), options(opt) {
  check_sizes("Conv2d", in, out, k);
  HF_CHECK(opt.stride > 0 && opt.padding >= 0, "Conv2d: stride must be positive and padding >= 0, got ", opt.stride,
           " and ", opt.padding);
  geometry_ = conv_geometry(opt.stride, opt.padding);
  weight = Tensor::empty({out, in, k, k}, dtype);
  init::kaiming_uniform_(weight, gen, std::sqrt(5.0));
  weight = register_parameter(opt.spectral_norm ? "weight_orig" : "weight", weight);
  if (opt.bias) bias = register_parameter("bias", init_bias(out, in * k * k, gen, dtype));
  if (opt.spectral_norm) sn.emplace(*this, "weight", weight, gen);
}

Tensor Conv2d::effective_weight() const { return sn ? sn->normalise(weight, false) : weight; }

std::string Conv2d::describe() const {
  std::ostringstream os;
  os << "Conv2d(" << in_channels << " -> " << out_channels << ", k" << kernel << " s" << options.stride << " p"
     << options.padding << (bias.defined() ? "" : ", no bias") << (sn ? ", spectral" : "") << ")";
  return os.str();
}

Tensor Conv2d::forward(const Tensor& x) const {
  check_shape(x, {-1, in_channels, -1, -1}, describe());
  const Tensor w = cast(sn ? sn->normalise(weight, is_training()) : weight, x.dtype());
  return conv2d(x, w, cast(bias, x.dtype()), geometry_);
}

Tensor Conv2d::forward(const Tensor& x, const ConvActivation& act) const {
  check_shape(x, {-1, in_channels, -1, -1}, describe());
  const Tensor w = cast(sn ? sn->normalise(weight, is_training()) : weight, x.dtype());
  return conv2d(x, w, cast(bias, x.dtype()), geometry_, act);
}

}  // namespace hf
