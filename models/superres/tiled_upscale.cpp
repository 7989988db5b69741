// Real-ESRGAN's tile_process (paper §3.5; spec §7.2), tiles on the thread pool.
#include "models/superres/tiled_upscale.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/core/threads.h"
#include "framework/ops/shape.h"

namespace hf::superres {

Tensor tiled_upscale(const pix2pix::ImageTranslator& G, const Tensor& x, const TileOptions& opt,
                     const std::function<void(int64_t, int64_t)>& progress) {
  HF_CHECK(x.defined() && x.dim() == 4 && x.size(1) == G.in_channels(), "upscale: input ", x.describe(),
           " should be [N, ", G.in_channels(), ", H, W]");
  HF_CHECK(!G.is_training(), "upscale: the network must be in eval mode");
  HF_CHECK(opt.tile >= 0 && opt.pad >= 0 && opt.max_tiles >= 0, "upscale: tile ", opt.tile, ", pad ", opt.pad,
           " and max_tiles ", opt.max_tiles, " must be >= 0");
  const int64_t N = x.size(0), H = x.size(2), W = x.size(3), s = G.scale(), m = G.size_multiple();
  HF_CHECK(H % m == 0 && W % m == 0, "upscale: the image (", W, "x", H, ") must have sides that are multiples of ",
           m, " for this network");
  const Tensor xin = contiguous(to_dtype(x, DType::f32));  // read where it lies when it is float32 already
  int64_t tile = opt.tile == 0 ? std::max(H, W) : (opt.tile + m - 1) / m * m;
  const int64_t pad = (opt.pad + m - 1) / m * m;  // padded tiles stay multiples of the network's size multiple
  const int64_t ty = (H + tile - 1) / tile, tx = (W + tile - 1) / tile;
  const int64_t total = opt.max_tiles > 0 ? std::min(ty * tx, opt.max_tiles) : ty * tx;
  const int64_t C = G.out_channels();
  Tensor out = Tensor::empty({N, C, H * s, W * s});
  float* po = out.data<float>();
  std::atomic<int64_t> done{0};
  std::mutex error_mutex;
  std::string error;
  const std::thread::id caller = std::this_thread::get_id();
  parallel_for(total, [&](int64_t t) {
    try {
      NoGradGuard ng;  // grad mode is per thread
      const int64_t y0 = (t / tx) * tile, x0 = (t % tx) * tile;
      const int64_t y1 = std::min(y0 + tile, H), x1 = std::min(x0 + tile, W);
      const int64_t py0 = std::max<int64_t>(y0 - pad, 0), px0 = std::max<int64_t>(x0 - pad, 0);
      const int64_t py1 = std::min(y1 + pad, H), px1 = std::min(x1 + pad, W);
      const Tensor in = slice(slice(xin, 2, py0, py1), 3, px0, px1).contiguous_copy();
      Tensor y = to_dtype(G.forward(in, nullptr), DType::f32);
      if (!y.is_contiguous()) y = y.contiguous_copy();  // (oneDNN's outputs are channels-last)
      HF_CHECK(y.dim() == 4 && y.size(0) == N && y.size(1) == C && y.size(2) == (py1 - py0) * s &&
                   y.size(3) == (px1 - px0) * s,
               "upscale: a tile ", in.describe(), " gave ", y.describe());
      const float* py = y.data<float>();
      const int64_t yw = y.size(3), yh = y.size(2), oy = (y0 - py0) * s, ox = (x0 - px0) * s;
      for (int64_t p = 0; p < N * C; ++p)
        for (int64_t r = 0; r < (y1 - y0) * s; ++r)
          std::copy_n(py + (p * yh + oy + r) * yw + ox, (x1 - x0) * s, po + (p * H * s + y0 * s + r) * W * s + x0 * s);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (error.empty()) error = e.what();
    }
#ifdef __GLIBC__
    // The tile's tensors are freed by now; glibc keeps freed memory in the thread's arena (tiles of several MiB
    // fragment it), which at 4096² grew the process by hundreds of MiB: give the free pages back after every tile.
    malloc_trim(0);
#endif
    const int64_t d = ++done;
    if (progress && std::this_thread::get_id() == caller) progress(d, total);
  });
  HF_CHECK(error.empty(), error);
  if (progress) progress(total, total);
  return out;
}

}  // namespace hf::superres
