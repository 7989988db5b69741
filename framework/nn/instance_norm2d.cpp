#include "framework/nn/instance_norm2d.h"

#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/ops/norm.h"

namespace hf {

InstanceNorm2d::InstanceNorm2d(int64_t c, double e) : channels(c), eps(e) {
  HF_CHECK(c > 0, "InstanceNorm2d: channels must be positive, got ", c);
}

Tensor InstanceNorm2d::forward(const Tensor& x) const {
  check_shape(x, {-1, channels, -1, -1}, "InstanceNorm2d");
  HF_CHECK(x.size(2) * x.size(3) > 1, "InstanceNorm2d: input ", x.describe(),
           " has one pixel per plane; instance statistics need more (a U-Net too deep for its input size?)");
  return instance_norm(x, Tensor(), Tensor(), Tensor(), Tensor(), /*use_input_stats=*/true, 0.1, eps);
}

}  // namespace hf
