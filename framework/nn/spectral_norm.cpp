#include "framework/nn/spectral_norm.h"

#include <cmath>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/ops/arith.h"
#include "framework/ops/matmul.h"
#include "framework/ops/reduce.h"
#include "framework/ops/shape.h"

namespace hf {

namespace {

// x / max(||x||, eps), as torch.nn.functional.normalize (dim 0 of a vector).
Tensor unit(const Tensor& x, double eps) {
  const double n = std::sqrt(sum(x * x).item());
  return x / std::max(n, eps);
}

Tensor random_unit(int64_t n, Generator& gen, DType dtype, double eps) {
  return unit(Tensor::randn({n}, gen, dtype), eps);
}

Tensor as_matrix(const Tensor& weight) { return reshape(contiguous(weight), {weight.size(0), -1}); }

}  // namespace

SpectralNorm::SpectralNorm(Module& owner, const std::string& name, const Tensor& weight, Generator& gen,
                           double eps_)
    : eps(eps_) {
  HF_CHECK(weight.defined() && weight.dim() >= 2, "SpectralNorm '", name, "': weight ", weight.describe(),
           " must have at least 2 dimensions");
  NoGradGuard ng;
  const int64_t h = weight.size(0), w = weight.numel() / h;
  u = owner.register_buffer(name + "_u", random_unit(h, gen, weight.dtype(), eps));
  v = owner.register_buffer(name + "_v", random_unit(w, gen, weight.dtype(), eps));
}

Tensor SpectralNorm::normalise(const Tensor& weight, bool training, int iterations) const {
  HF_CHECK(weight.size(0) == u.size(0) && weight.numel() / weight.size(0) == v.size(0), "SpectralNorm: weight ",
           weight.describe(), " does not match u ", u.describe(), " and v ", v.describe());
  Tensor uu = to_dtype(u, weight.dtype()), vv = to_dtype(v, weight.dtype());
  if (training && iterations > 0) {
    NoGradGuard ng;
    const Tensor m = as_matrix(weight.detach());
    for (int i = 0; i < iterations; ++i) {
      vv = unit(matmul(transpose(m, 0, 1), uu), eps);
      uu = unit(matmul(m, vv), eps);
    }
    Tensor u_buffer = u, v_buffer = v;  // handles: the persistent estimate, updated in place as torch does
    u_buffer.copy_(uu);
    v_buffer.copy_(vv);
    uu = uu.contiguous_copy();
    vv = vv.contiguous_copy();
  }
  const Tensor sig = sum(uu * matmul(as_matrix(weight), vv));
  return weight / sig;
}

double SpectralNorm::sigma(const Tensor& weight) const {
  NoGradGuard ng;
  const Tensor m = as_matrix(weight.detach());
  return sum(to_dtype(u, m.dtype()) * matmul(m, to_dtype(v, m.dtype()))).item();
}

}  // namespace hf
