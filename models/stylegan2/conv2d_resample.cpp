// conv2d_resample's up/down paths (paper §3.2; stylegan2-ada-pytorch torch_utils/ops/conv2d_resample.py).
#include "models/stylegan2/conv2d_resample.h"

#include "framework/core/error.h"
#include "framework/ops/ops.h"

namespace hf::stylegan2 {

Tensor conv2d_resample(const Tensor& x, const Tensor& w, const Tensor& f, int64_t up, int64_t down,
                       int64_t padding) {
  HF_CHECK(x.dim() == 4 && w.dim() == 4 && x.size(1) == w.size(1), "conv2d_resample: input ", x.describe(),
           " and weight ", w.describe(), " do not fit ([N, I, H, W] and [O, I, k, k])");
  HF_CHECK((up == 1 || up == 2) && (down == 1 || down == 2) && up * down <= 2,
           "conv2d_resample: up ", up, " and down ", down, " (one of them 2, or both 1)");
  const int64_t kw = w.size(3), kh = w.size(2);
  HF_CHECK(kw == kh, "conv2d_resample: square kernels only, got ", w.describe());
  const int64_t fw = f.defined() ? f.size(-1) : 1;
  int64_t p0 = padding, p1 = padding;
  if (up > 1) {
    p0 += (fw + up - 1) / 2;
    p1 += (fw - up) / 2;
  }
  if (down > 1) {
    p0 += (fw - down + 1) / 2;
    p1 += (fw - down) / 2;
  }
  if (down > 1 && kw == 1) {
    const Tensor y = upfirdn2d(x, f, 1, down, {p0, p1, p0, p1});
    return conv2d_nobias(y, w);
  }
  if (down > 1) {
    const Tensor y = upfirdn2d(x, f, 1, 1, {p0, p1, p0, p1});
    const Conv2dGeometry g = conv_geometry(down);
    return conv2d_nobias(y, w, g);
  }
  if (up > 1) {
    p0 -= kw - 1;
    p1 -= kw - up;
    const int64_t pt = std::max<int64_t>(std::min(-p0, -p1), 0);
    const Tensor y = conv_transpose2d(x, transpose(w, 0, 1), Tensor(), up, pt);
    return upfirdn2d(y, f, 1, 1, {p0 + pt, p1 + pt, p0 + pt, p1 + pt}, false, static_cast<double>(up * up));
  }
  const Conv2dGeometry g = conv_geometry(1, padding);
  return conv2d_nobias(x, w, g);
}

}  // namespace hf::stylegan2
