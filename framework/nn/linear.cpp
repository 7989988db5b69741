#include "framework/nn/linear.h"

#include <cmath>
#include <sstream>

#include "framework/core/error.h"
#include "framework/nn/init.h"
#include "framework/ops/arith.h"
#include "framework/ops/matmul.h"
#include "framework/ops/shape.h"

namespace hf {

namespace {

void check_features(const char* layer, int64_t in, int64_t out) {
  HF_CHECK(in > 0 && out > 0, layer, ": in_features and out_features must be positive, got ", in, " and ", out);
}

void check_input(const std::string& layer, const Tensor& x, int64_t in) {
  HF_CHECK(x.defined(), layer, ": undefined input");
  HF_CHECK(x.dim() >= 1 && x.size(-1) == in, layer, ": input ", x.describe(), " must have last dimension ", in);
}

}  // namespace

Linear::Linear(int64_t in, int64_t out, bool with_bias, Generator& gen, DType dtype)
    : in_features(in), out_features(out) {
  check_features("Linear", in, out);
  const double bound = 1.0 / std::sqrt(static_cast<double>(in));
  weight = Tensor::empty({out, in}, dtype);
  init::kaiming_uniform_(weight, gen, std::sqrt(5.0));  // == U(-bound, bound)
  weight = register_parameter("weight", weight);
  if (with_bias) {
    bias = Tensor::empty({out}, dtype);
    init::uniform_(bias, gen, -bound, bound);
    bias = register_parameter("bias", bias);
  }
}

std::string Linear::describe() const {
  std::ostringstream os;
  os << "Linear(" << in_features << " -> " << out_features << (bias.defined() ? "" : ", no bias") << ")";
  return os.str();
}

Tensor Linear::forward(const Tensor& x) const {
  check_input(describe(), x, in_features);
  return linear(x, weight, bias);
}

EqualizedLinear::EqualizedLinear(int64_t in, int64_t out, Generator& gen, EqualizedLinearOptions opt, DType dtype)
    : in_features(in), out_features(out) {
  check_features("EqualizedLinear", in, out);
  HF_CHECK(opt.lr_multiplier > 0.0, "EqualizedLinear: lr_multiplier must be positive, got ", opt.lr_multiplier);
  weight_gain = opt.lr_multiplier / std::sqrt(static_cast<double>(in));
  bias_gain = opt.lr_multiplier;
  // torch.randn([out, in]) / lr_multiplier
  weight = Tensor::empty({out, in}, dtype);
  init::normal_(weight, gen, 0.0, 1.0 / opt.lr_multiplier);
  weight = register_parameter("weight", weight);
  if (opt.bias) bias = register_parameter("bias", Tensor::full({out}, opt.bias_init, dtype));
}

std::string EqualizedLinear::describe() const {
  std::ostringstream os;
  os << "EqualizedLinear(" << in_features << " -> " << out_features;
  if (bias_gain != 1.0) os << ", lr_multiplier " << bias_gain;
  if (!bias.defined()) os << ", no bias";
  os << ")";
  return os.str();
}

Tensor EqualizedLinear::forward(const Tensor& x) const {
  check_input(describe(), x, in_features);
  Tensor w = weight.dtype() == x.dtype() ? weight : to_dtype(weight, x.dtype());
  w = w * weight_gain;
  Tensor b;
  if (bias.defined()) {
    b = bias.dtype() == x.dtype() ? bias : to_dtype(bias, x.dtype());
    if (bias_gain != 1.0) b = b * bias_gain;  // as the reference: no op recorded when the gain is 1
  }
  return linear(x, w, b);
}

}  // namespace hf
