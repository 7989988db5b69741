#include "framework/nn/conv_transpose2d.h"

#include <cmath>
#include <sstream>

#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/nn/init.h"
#include "framework/ops/conv.h"
#include "framework/ops/shape.h"

namespace hf {

ConvTranspose2d::ConvTranspose2d(int64_t in, int64_t out, int64_t k, int64_t s, int64_t p, bool with_bias,
                                 Generator& gen, DType dtype)
    : in_channels(in), out_channels(out), kernel(k), stride(s), padding(p) {
  HF_CHECK(in > 0 && out > 0 && k > 0, "ConvTranspose2d: channels and kernel must be positive, got ", in, " -> ",
           out, ", kernel ", k);
  HF_CHECK(s > 0 && p >= 0, "ConvTranspose2d: stride must be positive and padding >= 0, got ", s, " and ", p);
  weight = Tensor::empty({in, out, k, k}, dtype);
  init::kaiming_uniform_(weight, gen, std::sqrt(5.0));
  weight = register_parameter("weight", weight);
  if (with_bias) {
    bias = Tensor::empty({out}, dtype);
    init::fan_in_uniform_(bias, gen, out * k * k);
    bias = register_parameter("bias", bias);
  }
}

std::string ConvTranspose2d::describe() const {
  std::ostringstream os;
  os << "ConvTranspose2d(" << in_channels << " -> " << out_channels << ", k" << kernel << " s" << stride << " p"
     << padding << (bias.defined() ? "" : ", no bias") << ")";
  return os.str();
}

Tensor ConvTranspose2d::forward(const Tensor& x) const {
  check_shape(x, {-1, in_channels, -1, -1}, describe());
  return conv_transpose2d(x, to_dtype(weight, x.dtype()),
                          bias.defined() ? to_dtype(bias, x.dtype()) : bias, stride, padding);
}

}  // namespace hf
