#include "framework/nn/batch_norm2d.h"

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/ops/norm.h"
#include "framework/ops/shape.h"

namespace hf {

BatchNorm2d::BatchNorm2d(int64_t c, double e, double m, DType dtype) : channels(c), eps(e), momentum(m) {
  HF_CHECK(c > 0, "BatchNorm2d: channels must be positive, got ", c);
  weight = register_parameter("weight", Tensor::ones({c}, dtype));
  bias = register_parameter("bias", Tensor::zeros({c}, dtype));
  running_mean = register_buffer("running_mean", Tensor::zeros({c}, dtype));
  running_var = register_buffer("running_var", Tensor::ones({c}, dtype));
  num_batches_tracked = register_buffer("num_batches_tracked", Tensor::zeros({}, DType::i64));
}

Tensor BatchNorm2d::forward(const Tensor& x) const {
  check_shape(x, {-1, channels, -1, -1}, "BatchNorm2d");
  const bool training = is_training();
  HF_CHECK(!training || x.size(0) * x.size(2) * x.size(3) > 1, "BatchNorm2d: input ", x.describe(),
           " has one value per channel; batch statistics need more (batch 1 at a 1x1 bottleneck?)");
  const DType dt = x.dtype();
  if (training) {
    NoGradGuard ng;
    Tensor count = num_batches_tracked;  // a handle: the buffer itself
    count.fill_(count.item() + 1);
  }
  if (dt == running_mean.dtype())
    return batch_norm(x, running_mean, running_var, weight, bias, training, momentum, eps);
  // Another dtype (a float64 check of a float32 module): statistics in x's dtype, copied back.
  Tensor rm = to_dtype(running_mean, dt).contiguous_copy(), rv = to_dtype(running_var, dt).contiguous_copy();
  Tensor y = batch_norm(x, rm, rv, to_dtype(weight, dt), to_dtype(bias, dt), training, momentum, eps);
  if (training) {
    NoGradGuard ng;
    Tensor mean_buffer = running_mean, var_buffer = running_var;
    mean_buffer.copy_(rm);
    var_buffer.copy_(rv);
  }
  return y;
}

}  // namespace hf
