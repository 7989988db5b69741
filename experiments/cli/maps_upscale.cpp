// headforge maps upscale --weights CKPT [--weights CKPT2] --in IMG --out IMG [--tile T] [--tile-pad P]: any texture
// through a super-resolution network (paper §3.5; issue 13), as artists use realesrgan-ncnn-vulkan: 8/16-bit PNG,
// JPEG, TIFF and float EXR in, the same format and bit depth out. The network sees the file's values unchanged
// ([0, 1] for integer formats), as Real-ESRGAN's inference does; alpha goes through the network separately (a
// 3-channel network sees it as grey RGB and gives back its luma, Real-ESRGAN's alpha_upsampler). Several --weights
// chain (256 -> 1024 -> 4096). Sides that are not multiples of the network's size multiple are padded by edge
// repetition and the output cropped. A missing input exits 1 and writes nothing; a bad option exits 2.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "experiments/cli/verbs.h"
#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "framework/ops/arith.h"
#include "framework/ops/concat.h"
#include "framework/ops/shape.h"
#include "models/superres/superres_model.h"
#include "models/superres/upscale_image.h"

namespace hf::cli {

namespace fs = std::filesystem;

namespace {

struct UpscaleOptions {
  std::vector<std::string> weights;
  std::string in, out;
  int64_t tile = 128, tile_pad = 10;
};

io::PixelFormat format_of(const std::string& pixel_type) {
  if (pixel_type == "uint8") return io::PixelFormat::uint8;
  if (pixel_type == "uint16") return io::PixelFormat::uint16;
  if (pixel_type == "half") return io::PixelFormat::half;
  return io::PixelFormat::float32;
}

// `t` repeated n times along `axis`.
Tensor expand_copy(const Tensor& t, int64_t n, int64_t axis) {
  Tensors parts(static_cast<size_t>(n), t);
  return concat(parts, axis);
}

// The networks in turn on [C, H, W]; progress on a terminal once a run passes a second.
Tensor run_chain(const std::vector<superres::LoadedSuperres>& nets, const Tensor& img, const UpscaleOptions& o,
                 const std::string& what) {
  Tensor x = img;
  const bool tty = isatty(fileno(stderr)) != 0;
  const auto start = std::chrono::steady_clock::now();
  bool shown = false;
  for (size_t k = 0; k < nets.size(); ++k) {
    auto progress = [&](int64_t done, int64_t total) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!tty || s < 1.0) return;
      std::fprintf(stderr, "\rheadforge: upscaling %s, network %zu/%zu: tile %lld/%lld (%.0f s)", what.c_str(), k + 1,
                   nets.size(), static_cast<long long>(done), static_cast<long long>(total), s);
      shown = true;
    };
    x = superres::upscale_image(*nets[k].G, x, {.tile = o.tile, .pad = o.tile_pad}, progress);
  }
  if (shown) std::fprintf(stderr, "\n");
  return x;
}

void run_upscale(const UpscaleOptions& o) {
  std::error_code ec;
  HF_CHECK(fs::is_regular_file(o.in, ec), "--in '", o.in, "': file not found");
  std::vector<superres::LoadedSuperres> nets;
  for (const std::string& w : o.weights) {
    HF_CHECK(fs::is_regular_file(w, ec), "--weights '", w, "': file not found");
    nets.push_back(superres::load_superres(w));
    if (nets.size() > 1)
      HF_CHECK(nets.back().G->in_channels() == nets[nets.size() - 2].G->out_channels(), "--weights '", w, "' takes ",
               nets.back().G->in_channels(), " channels, but the network before it gives ",
               nets[nets.size() - 2].G->out_channels());
  }
  const io::ImageInfo info = io::probe_image(o.in);
  const Tensor img = io::read_image(o.in);  // the stored values, unchanged
  const int64_t C = img.size(0), net_c = nets.front().G->in_channels();
  const bool alpha = C == 2 || C == 4;
  const int64_t colour = alpha ? C - 1 : C;
  HF_CHECK(colour == net_c, "--in '", o.in, "' has ", colour, " colour channel", colour == 1 ? "" : "s",
           alpha ? " and alpha" : "", ", but the network '", o.weights.front(), "' takes ", net_c);
  Tensor out = run_chain(nets, colour == C ? img : slice(img, 0, 0, colour).contiguous_copy(), o, o.in);
  if (alpha) {
    const Tensor a = slice(img, 0, C - 1, C).contiguous_copy();
    Tensor up = run_chain(nets, net_c == 1 ? a : expand_copy(a, net_c, 0), o, "alpha of " + o.in);
    if (net_c == 3) {  // back to one channel by the luma weights Real-ESRGAN (cv2 BGR2GRAY) uses
      up = slice(up, 0, 0, 1) * 0.299 + slice(up, 0, 1, 2) * 0.587 + slice(up, 0, 2, 3) * 0.114;
    } else if (net_c != 1) {
      up = slice(up, 0, 0, 1);
    }
    out = concat({out, up}, 0);
  }
  io::ImageWriteOptions w;
  w.format = format_of(info.pixel_type);
  io::write_image(o.out, out, w);
  std::cerr << "headforge: wrote " << o.out << " (" << out.size(2) << "x" << out.size(1) << ", " << info.pixel_type
            << ", from " << img.size(2) << "x" << img.size(1) << ")\n";
}

}  // namespace

void register_maps_upscale(CLI::App& maps) {
  auto o = std::make_shared<UpscaleOptions>();
  CLI::App* sub = maps.add_subcommand(
      "upscale", "Super-resolution of any texture by a superres checkpoint (or converted Real-ESRGAN weights), tiled; "
                 "the same format and bit depth out");
  sub->add_option("--weights", o->weights, "A superres checkpoint; repeat to chain networks (1K, then 4K)")
      ->required();
  sub->add_option("--in", o->in, "The image: PNG (8/16-bit), JPEG, TIFF or EXR; alpha is upscaled separately")
      ->required();
  sub->add_option("--out", o->out, "The file to write (any of those formats)")->required();
  sub->add_option("--tile", o->tile, "Tile side in input pixels (0: the whole image at once)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--tile-pad", o->tile_pad, "Input pixels of context around each tile (Real-ESRGAN's tile_pad)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->callback([o] { run_upscale(*o); });
}

}  // namespace hf::cli
