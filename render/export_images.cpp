#include "render/export_images.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <sstream>

#include "framework/core/error.h"
#include "framework/io/image/image.h"

namespace hf::render {

namespace fs = std::filesystem;

namespace {

// The bytes io::write_image writes for `image` (through a private temp file, removed afterwards).
std::string png_bytes(const Tensor& image, const io::ImageWriteOptions& w) {
  static std::atomic<int> counter{0};
  const fs::path tmp = fs::temp_directory_path() /
                       ("hf-export-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)) + ".png");
  struct Remove {
    fs::path p;
    ~Remove() {
      std::error_code ec;
      fs::remove(p, ec);
    }
  } remove{tmp};
  io::write_image(tmp, image, w);
  std::ifstream in(tmp, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  HF_CHECK(in.good() || in.eof(), "export: cannot read back the encoded image ", tmp.string());
  return bytes;
}

}  // namespace

ExportImages export_images(const HeadFolder& head) {
  const SurfaceMaps maps = read_surface_maps(head);
  ExportImages out;
  io::ImageWriteOptions colour;
  colour.tensor = io::ColorEncoding::linear;
  colour.file = io::ColorEncoding::srgb;
  colour.format = io::PixelFormat::uint8;
  out.reflectance_png = png_bytes(maps.reflectance, colour);
  io::ImageWriteOptions data;
  data.format = io::PixelFormat::uint16;
  if (maps.normal.defined()) out.normal_png = png_bytes(maps.normal, data);
  if (maps.specular.defined()) {
    const int64_t H = maps.specular.size(1), W = maps.specular.size(2);
    const std::vector<float> s = maps.specular.to_vector<float>();
    std::vector<float> rgba;
    rgba.reserve(s.size() * 4);
    for (int c = 0; c < 4; ++c) rgba.insert(rgba.end(), s.begin(), s.end());
    out.specular_png = png_bytes(Tensor::from_vector(rgba, {4, H, W}), data);
  }
  return out;
}

}  // namespace hf::render
