// Non-fused modulated convolution (paper §3.2; stylegan2-ada-pytorch training/networks.py modulated_conv2d).
#include "models/stylegan2/modulated_conv.h"

#include "framework/autograd/node.h"
#include "framework/core/error.h"
#include "framework/ops/kernels.h"
#include "framework/ops/ops.h"
#include "models/stylegan2/conv2d_resample.h"

namespace hf::stylegan2 {

namespace {

// x * d + n in one pass instead of two (stylegan2-ada's torch_utils/ops/fma.py): d [N, C, 1, 1] the demodulation
// coefficients, n the noise, broadcast over the channels. The gradients are the product's and the sum's, written
// with the engine's ops so that they differentiate again.
Tensor demodulate_add_noise(const Tensor& x, const Tensor& d, const Tensor& n) {
  HF_CHECK(broadcast_shapes(broadcast_shapes(x.shape(), d.shape(), "modulated_conv2d"), n.shape(),
                            "modulated_conv2d") == x.shape() &&
               d.dtype() == x.dtype() && n.dtype() == x.dtype(),
           "modulated_conv2d: demodulation ", d.describe(), " and noise ", n.describe(), " do not fit the output ",
           x.describe());
  const Tensor y = dispatch_float(x.dtype(), "modulated_conv2d", [&]<typename T>() {
    return kernels::map3<T, T>(x, d, n, x.shape(), x.dtype(), [](T a, T b, T c) { return a * b + c; });
  });
  const Shape ds = d.shape(), ns = n.shape();
  return record("demodulate_add_noise", {x, d, n}, y, {x, d}, [ds, ns](const BackwardContext& c) {
    Tensor gx, gd, gn;
    if (c.needs_input_grad(0)) gx = c.grad() * c.saved(1);
    if (c.needs_input_grad(1)) gd = sum_to(c.grad() * c.saved(0), ds);
    if (c.needs_input_grad(2)) gn = sum_to(c.grad(), ns);
    return Tensors{gx, gd, gn};
  });
}

}  // namespace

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
  const Tensor n = !noise.defined() || noise.dtype() == y.dtype() ? noise : to_dtype(noise, y.dtype());
  if (demodulate) {
    const Tensor d = reshape(demodulation_coefficients(w, s), {N, -1, 1, 1});
    return n.defined() ? demodulate_add_noise(y, d, n) : y * d;
  }
  return n.defined() ? y + n : y;
}

}  // namespace hf::stylegan2
