// headforge maps normals|integrate|sobel|ica: the deterministic map tools (and upscale, maps_upscale.cpp), each
// wrapping the function `prepare` uses, so the tools and the datasets agree (paper §3.4: normals from displacement
// by a Fast Fourier convolution; spec §1.3, §1.4, §6.2): spectral_normals / frankot_chellappa
// (datasets/prepare/frankot_chellappa.h, mirror padding), sobel_magnitude of luminance (sobel.h), Tsumura ICA
// (tsumura_ica.h). Any image size. Float files (EXR, float TIFF) hold raw values; PNG normals hold (n + 1) / 2. A
// missing or unreadable input exits 1 naming it and writes nothing; a missing or bad option exits 2.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "datasets/prepare/frankot_chellappa.h"
#include "datasets/prepare/sobel.h"
#include "datasets/prepare/tsumura_ica.h"
#include "experiments/cli/verbs.h"
#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "framework/ops/shape.h"

namespace hf::cli {

namespace fs = std::filesystem;

namespace {

struct MapsOptions {
  std::string in, out, mask;
  double strength = 1.0;
  std::string convention = "opengl";
  double scale = 0.0;   // sobel: the divisor (0: the image's own 99.5th percentile)
  uint64_t seed = 0;    // ica
};

// A file extension that holds raw floats.
bool is_float_file(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ".exr" || e == ".tif" || e == ".tiff";
}

// EXR / TIFF outputs hold float32 (raw values at full precision), PNG 16-bit.
io::ImageWriteOptions output_format(const fs::path& p) {
  io::ImageWriteOptions w;
  if (is_float_file(p)) w.format = io::PixelFormat::float32;
  return w;
}

// Reads an input image, an error naming the option and the file when it is missing or unreadable.
Tensor read_input(const std::string& option, const std::string& file, io::ImageReadOptions opt = {}) {
  std::error_code ec;
  HF_CHECK(fs::is_regular_file(file, ec), option, " '", file, "': file not found");
  return io::read_image(file, opt);
}

// Channel c of a [C, H, W] image as [1, H, W].
Tensor channel(const Tensor& img, int64_t c) { return slice(img, 0, c, c + 1).contiguous_copy(); }

// One grey channel: the image itself, or the mean of its colour channels (alpha dropped).
Tensor grey(const Tensor& img) {
  const int64_t C = img.size(0);
  if (C <= 2) return channel(img, 0);
  Tensor g = channel(img, 0);
  float* p = g.data<float>();
  const Tensor c = img.contiguous_copy();
  const float* s = c.data<float>();
  const int64_t n = img.size(1) * img.size(2);
  for (int64_t i = 0; i < n; ++i) p[i] = (s[i] + s[n + i] + s[2 * n + i]) / 3.0f;
  return g;
}

void flip_green(Tensor& n) {
  float* p = n.data<float>();
  const int64_t hw = n.size(1) * n.size(2);
  for (int64_t i = 0; i < hw; ++i) p[hw + i] = -p[hw + i];
}

void run_normals(const MapsOptions& o) {
  const Tensor d = grey(read_input("--in", o.in));
  // d in texel units: spectral_normals divides the texel-step derivative by its texel size, so 1 / s gives s dd/dx.
  Tensor n = data::spectral_normals(d, 1.0 / o.strength);
  if (o.convention == "directx") flip_green(n);
  if (!is_float_file(o.out)) {
    float* p = n.data<float>();
    for (int64_t i = 0; i < n.numel(); ++i) p[i] = 0.5f * (p[i] + 1.0f);
  }
  io::write_image(o.out, n, output_format(o.out));
  std::cerr << "headforge: wrote " << o.out << " (" << d.size(2) << "x" << d.size(1) << " normals, " << o.convention
            << ")\n";
}

void run_integrate(const MapsOptions& o) {
  Tensor n = read_input("--in", o.in);
  HF_CHECK(n.size(0) >= 3, "--in '", o.in, "': a normal map needs 3 channels, the file has ", n.size(0));
  n = slice(n, 0, 0, 3).contiguous_copy();
  if (!is_float_file(o.in)) {
    float* p = n.data<float>();
    for (int64_t i = 0; i < n.numel(); ++i) p[i] = 2.0f * p[i] - 1.0f;
  }
  if (o.convention == "directx") flip_green(n);
  const Tensor d = data::frankot_chellappa(n, 1.0 / o.strength);
  io::write_image(o.out, d, output_format(o.out));
  std::cerr << "headforge: wrote " << o.out << " (zero-mean height in texel units)\n";
}

void run_sobel(const MapsOptions& o) {
  const Tensor img = read_input("--in", o.in);  // the stored values (sRGB-encoded for a colour map, as prepare)
  const Tensor y = img.size(0) >= 3 ? data::luminance(slice(img, 0, 0, 3).contiguous_copy())
                                    : reshape(channel(img, 0), {img.size(1), img.size(2)});
  const Tensor mag = data::sobel_magnitude(y);
  double scale = o.scale;
  if (scale <= 0) {
    std::vector<float> v = mag.contiguous_copy().to_vector<float>();
    scale = data::percentile(v, 99.5);
  }
  const Tensor h = data::normalise_high_frequency(mag, scale);
  io::write_image(o.out, reshape(h, {1, img.size(1), img.size(2)}), output_format(o.out));
  std::cerr << "headforge: wrote " << o.out << " (Sobel magnitude / " << scale << ", clipped to [0, 1])\n";
}

void run_ica(const MapsOptions& o) {
  const Tensor c = read_input("--in", o.in, {.file = io::ColorEncoding::srgb, .tensor = io::ColorEncoding::linear});
  HF_CHECK(c.size(0) >= 3, "--in '", o.in, "': an albedo needs 3 colour channels, the file has ", c.size(0));
  const Tensor lin = slice(c, 0, 0, 3).contiguous_copy();
  std::vector<Tensor> masks;
  if (!o.mask.empty()) {
    const Tensor m = read_input("--mask", o.mask, {.width = c.size(2), .height = c.size(1)});
    Tensor u = Tensor::empty({c.size(1), c.size(2)}, DType::u8);
    const Tensor g = grey(m);
    const float* s = g.data<float>();
    uint8_t* d = u.data<uint8_t>();
    int64_t on = 0;
    for (int64_t i = 0; i < u.numel(); ++i) on += (d[i] = s[i] > 0.5f ? 1 : 0);
    HF_CHECK(on > 0, "--mask '", o.mask, "': no texel is set (> 0.5)");
    masks.push_back(u);
  }
  const data::TsumuraIca ica = data::fit_tsumura_ica({lin}, masks, o.seed);
  io::write_image(o.out, data::melanin_hemoglobin_map(ica, lin), output_format(o.out));
  std::cerr << "headforge: wrote " << o.out << " (melanin, hemoglobin, eumelanin share; ICA on " << ica.pixels
            << " texels)\n";
}

// The output option with an extension check (a usage error when the format cannot hold the values).
void add_out(CLI::App* sub, MapsOptions& o, bool float_only) {
  auto* opt = sub->add_option("--out", o.out, float_only ? "The file to write (.exr or .tif: raw floats)"
                                                           : "The file to write (.png 16-bit, or .exr raw)")
                  ->required();
  if (float_only)
    opt->check(CLI::Validator(
        [](std::string& v) {
          return is_float_file(v) ? std::string() : "a height map can be negative: write .exr or .tif, not '" + v + "'";
        },
        "FLOAT FILE"));
}

}  // namespace

void register_maps(CLI::App& app) {
  auto o = std::make_shared<MapsOptions>();
  CLI::App* maps = app.add_subcommand("maps", "Map tools: normals from displacement (FFT), integrate, sobel, ica (the "
                                              "functions prepare uses), upscale (super-resolution)");
  maps->require_subcommand(1);
  const std::vector<std::string> conventions{"opengl", "directx"};

  CLI::App* normals = maps->add_subcommand(
      "normals", "Tangent-space normals of a displacement by spectral derivatives with mirror padding: n = "
                 "normalize(-s dd/dx, -s dd/dy, 1), d in texel units, x rightwards, y upwards (opengl)");
  normals->add_option("--in", o->in, "The displacement (one channel; colour channels are averaged)")->required();
  add_out(normals, *o, false);
  normals->add_option("--strength", o->strength, "s: height scale (texels of height per unit of d)")
      ->check(CLI::PositiveNumber);
  normals->add_option("--convention", o->convention, "opengl (y up, the datasets' convention) or directx (y negated)")
      ->check(CLI::IsMember(conventions));
  normals->callback([o] { run_normals(*o); });

  CLI::App* integrate = maps->add_subcommand(
      "integrate", "Frankot-Chellappa integration of a normal map into a zero-mean height in texel units (the "
                   "inverse of maps normals)");
  integrate->add_option("--in", o->in, "The normal map (.png holds (n + 1) / 2, .exr raw components)")->required();
  add_out(integrate, *o, true);
  integrate->add_option("--strength", o->strength, "s: the strength the normals were made with")
      ->check(CLI::PositiveNumber);
  integrate->add_option("--convention", o->convention, "opengl or directx")->check(CLI::IsMember(conventions));
  integrate->callback([o] { run_integrate(*o); });

  CLI::App* sobel = maps->add_subcommand(
      "sobel", "The high-frequency map H as prepare makes it: Sobel magnitude of the luminance of the stored values, "
               "divided by a constant and clipped to [0, 1]");
  sobel->add_option("--in", o->in, "The image (a colour map as stored, sRGB-encoded; or one grey channel)")
      ->required();
  add_out(sobel, *o, false);
  sobel->add_option("--scale", o->scale,
                    "The divisor (prepare: the training split's 99.5th percentile); default: this image's own")
      ->check(CLI::PositiveNumber);
  sobel->callback([o] { run_sobel(*o); });

  CLI::App* ica = maps->add_subcommand(
      "ica", "The melanin/hemoglobin map M of one albedo by Tsumura's ICA (as prepare when a scan set has no M)");
  ica->add_option("--in", o->in, "The albedo (sRGB-encoded colour)")->required();
  ica->add_option("--mask", o->mask, "Skin mask (grey, > 0.5 = skin) of the same size; default: every texel");
  add_out(ica, *o, false);
  ica->add_option("--seed", o->seed, "FastICA's starting rotation");
  ica->callback([o] { run_ica(*o); });

  register_maps_upscale(*maps);
}

}  // namespace hf::cli
