// Non-fused modulated convolution (paper §3.2; stylegan2-ada-pytorch training/networks.py modulated_conv2d).
#include "models/stylegan2/modulated_conv.h"

#include "framework/core/error.h"
#include "framework/ops/ops.h"
#include "models/stylegan2/conv2d_resample.h"

namespace hf::stylegan2 {

Tensor demodulation_coefficients(const Tensor& weight, const Tensor& styles) {
  const Tensor wsq = sum(square(weight), {2, 3});  // [O, I]
  return rsqrt(matmul(square(styles), transpose(wsq, 0, 1)) + 1e-8);
}

Tensor modulated_conv2d(const Tensor& x, const Tensor& weight, const Tensor& styles, const Tensor& noise,
                        bool demodulate, const Tensor& filter, int64_t up, int64_t padding) {
  HF_CHECK(x.dim() == 4 && weight.dim() == 4 && styles.dim() == 2 && styles.size(0) == x.size(0) &&
               styles.size(1) == x.size(1) && weight.size(1) == x.size(1),
           "modulated_conv2d: input ", x.describe(), ", weight ", weight.describe(), " and styles ",
           styles.describe(), " do not fit ([N, I, H, W], [O, I, k, k], [N, I])");
  const int64_t N = x.size(0);
  const Tensor w = weight.dtype() == x.dtype() ? weight : to_dtype(weight, x.dtype());
  const Tensor s = styles.dtype() == x.dtype() ? styles : to_dtype(styles, x.dtype());
  Tensor y = conv2d_resample(x * reshape(s, {N, -1, 1, 1}), w, filter, up, 1, padding);
  if (demodulate) y = y * reshape(demodulation_coefficients(w, s), {N, -1, 1, 1});
  if (noise.defined()) y = y + (noise.dtype() == y.dtype() ? noise : to_dtype(noise, y.dtype()));
  return y;
}

}  // namespace hf::stylegan2
