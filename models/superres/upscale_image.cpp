// A whole map through one super-resolution network (upscale_image.h).
#include "models/superres/upscale_image.h"

#include "framework/core/error.h"
#include "framework/ops/concat.h"
#include "framework/ops/shape.h"

namespace hf::superres {

namespace {

// [C, H, W] padded at the bottom and right by edge repetition to multiples of m.
Tensor pad_to_multiple(const Tensor& img, int64_t m) {
  const int64_t H = img.size(1), W = img.size(2), ph = (m - H % m) % m, pw = (m - W % m) % m;
  if (ph == 0 && pw == 0) return img;
  Tensor out = img;
  if (pw) out = concat({out, concat(Tensors(static_cast<size_t>(pw), slice(out, 2, W - 1, W)), 2)}, 2);
  if (ph) out = concat({out, concat(Tensors(static_cast<size_t>(ph), slice(out, 1, H - 1, H)), 1)}, 1);
  return out.contiguous_copy();
}

}  // namespace

Tensor upscale_image(const pix2pix::ImageTranslator& G, const Tensor& image, const TileOptions& opt,
                     const std::function<void(int64_t, int64_t)>& progress) {
  HF_CHECK(image.defined() && image.dim() == 3 && image.size(0) == G.in_channels(), "superres: the map ",
           image.describe(), " should be [", G.in_channels(), ", H, W] for this network");
  const int64_t H = image.size(1), W = image.size(2), s = G.scale();
  const Tensor y = tiled_upscale(G, unsqueeze(pad_to_multiple(image, G.size_multiple()), 0), opt, progress);
  return slice(slice(select(y, 0, 0), 1, 0, H * s), 2, 0, W * s);  // a view: no second copy of a 4096^2 map
}

}  // namespace hf::superres
