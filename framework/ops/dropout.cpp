#include "framework/ops/dropout.h"

#include "framework/autograd/node.h"
#include "framework/ops/arith.h"
#include "framework/ops/kernels.h"

namespace hf {

Tensor dropout(const Tensor& x, double p, bool training, Generator& gen) {
  HF_CHECK(x.defined(), "dropout: undefined input");
  HF_CHECK(p >= 0.0 && p < 1.0, "dropout: probability p = ", p, " must be in [0, 1) (input ", x.describe(), ")");
  if (!training || p == 0.0) return x;
  // The scaled mask: 0 where dropped, 1 / (1 - p) where kept; drawn sequentially so it is deterministic.
  Tensor mask = Tensor::empty(x.shape(), x.dtype());
  dispatch_float(x.dtype(), "dropout", [&]<typename T>() {
    T* m = mask.data<T>();
    const T scale = static_cast<T>(1.0 / (1.0 - p));
    for (int64_t i = 0, n = mask.numel(); i < n; ++i) m[i] = gen.uniform() >= p ? scale : T(0);
  });
  Tensor y = dispatch_float(x.dtype(), "dropout", [&]<typename T>() {
    return kernels::map2<T>(x, mask, x.shape(), [](T a, T b) { return a * b; });
  });
  return record("dropout", {x}, y, {mask}, [](const BackwardContext& c) { return Tensors{c.grad() * c.saved(0)}; });
}

}  // namespace hf
