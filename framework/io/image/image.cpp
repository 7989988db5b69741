// Image I/O through OpenImageIO; the rules (layout, encodings, quantisation, atomic writes) are in image.h.
#include "framework/io/image/image.h"

#include <fcntl.h>
#include <unistd.h>

#include <OpenImageIO/filter.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <system_error>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/unwritable.h"
#include "framework/ops/shape.h"

namespace hf::io {
namespace fs = std::filesystem;

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double linear_to_srgb(double l) { return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055; }

namespace {

std::string quoted(const fs::path& p) { return detail::concat("'", p.string(), "'"); }

// OIIO's messages can span lines; one line reads better inside ours.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "no detail from OpenImageIO" : s;
}

// libpng's default error handler, which OIIO 2.4's PNG reader keeps, prints "libpng error: ..." on stderr before OIIO
// hands us the same failure; while any decode runs, fd 2 points at /dev/null (our own message follows).
class QuietStderr {
 public:
  QuietStderr() {
    std::lock_guard<std::mutex> lock(mutex());
    if (users()++ > 0) return;
    std::cerr.flush();
    std::fflush(stderr);
    saved() = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved() >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::lock_guard<std::mutex> lock(mutex());
    if (--users() > 0) return;
    std::fflush(stderr);
    if (saved() >= 0) {
      ::dup2(saved(), 2);
      ::close(saved());
      saved() = -1;
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static int& users() {
    static int n = 0;
    return n;
  }
  static int& saved() {
    static int fd = -1;
    return fd;
  }
};

bool is_alpha(int64_t c, int64_t channels) { return (channels == 2 && c == 1) || (channels == 4 && c == 3); }

// Converts one value between encodings (identity when they agree).
double transcode(double v, ColorEncoding from, ColorEncoding to) {
  if (from == to) return v;
  return from == ColorEncoding::srgb ? srgb_to_linear(v) : linear_to_srgb(v);
}

std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& ch : e) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return e;
}

std::string type_name(OIIO::TypeDesc t) {
  if (t == OIIO::TypeDesc::UINT8) return "uint8";
  if (t == OIIO::TypeDesc::UINT16) return "uint16";
  if (t == OIIO::TypeDesc::HALF) return "half";
  if (t == OIIO::TypeDesc::FLOAT) return "float";
  if (t == OIIO::TypeDesc::UINT32) return "uint32";  // OIIO's own name for it is a bare "uint"
  return t.c_str();
}

// Opens `path` for reading with alpha left unassociated; errors name the file.
std::unique_ptr<OIIO::ImageInput> open_input(const fs::path& path, const char* op) {
  std::error_code ec;
  HF_CHECK(fs::exists(path, ec), op, ": ", quoted(path), ": no such file");
  HF_CHECK(fs::is_regular_file(path, ec), op, ": ", quoted(path), ": not a regular file");
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in;
  {
    QuietStderr quiet;
    in = OIIO::ImageInput::open(path.string(), &config);
  }
  if (!in) HF_FAIL(op, ": ", quoted(path), ": cannot read it as an image (", one_line(OIIO::geterror()), ")");
  const OIIO::ImageSpec& s = in->spec();
  HF_CHECK(s.width > 0 && s.height > 0 && s.depth == 1 && s.nchannels > 0, op, ": ", quoted(path),
           ": expected a 2-D image, the file holds ", s.width, "x", s.height, "x", s.depth, " with ", s.nchannels,
           " channels");
  // The header's size is checked before any pixel buffer exists: a forged header cannot make us allocate gigabytes.
  HF_CHECK(s.width <= kMaxImageSide && s.height <= kMaxImageSide &&
               int64_t{s.width} * s.height <= kMaxImagePixels && s.nchannels <= 4,
           op, ": ", quoted(path), ": the file declares ", s.width, "x", s.height, " pixels with ", s.nchannels,
           " channels; expected at most ", kMaxImageSide, " pixels a side, ", kMaxImagePixels,
           " pixels in all and 1 to 4 channels");
  const OIIO::TypeDesc f = s.format;
  HF_CHECK(f == OIIO::TypeDesc::UINT8 || f == OIIO::TypeDesc::UINT16 || f == OIIO::TypeDesc::HALF ||
               f == OIIO::TypeDesc::FLOAT,
           op, ": ", quoted(path), ": stores ", type_name(f),
           " samples; expected 8- or 16-bit unsigned integers, half or float");
  return in;
}

ImageInfo info_of(const OIIO::ImageInput& in) {
  const OIIO::ImageSpec& s = in.spec();
  return ImageInfo{s.width, s.height, s.nchannels, in.format_name(), type_name(s.format)};
}

// A fresh name in the target's folder, keeping the extension so OIIO picks the same writer.
fs::path temp_sibling(const fs::path& target) {
  static std::atomic<uint64_t> counter{0};
  const std::string name = detail::concat(".", target.stem().string(), ".tmp-", ::getpid(), "-", counter.fetch_add(1),
                                          target.extension().string());
  return target.parent_path() / name;
}

// Values written a strip: 1 MiB of float32 (21 rows of a 4096-wide RGB map).
constexpr int64_t kWriteStripValues = int64_t{1} << 18;

// A float32 [C, H, W] tensor read where it lies, any strides (a view such as `maps upscale`'s crop is not copied).
struct StridedImage {
  Tensor t;  // keeps the storage alive
  const float* base = nullptr;
  int64_t sc = 0, sy = 0, sx = 0;
  float at(int64_t k, int64_t y, int64_t x) const { return base[k * sc + y * sy + x * sx]; }
};

// Checks a [C, H, W] floating tensor (C in 1..4, not empty) and returns it as float32 without copying when it is.
StridedImage strided_image(const Tensor& image, const char* op, int64_t& c, int64_t& h, int64_t& w) {
  HF_CHECK(image.defined(), op, ": undefined tensor");
  HF_CHECK(image.dim() == 3 && is_floating(image.dtype()), op, ": expected a float [C, H, W] image, got ",
           image.describe());
  c = image.size(0), h = image.size(1), w = image.size(2);
  HF_CHECK(c >= 1 && c <= 4 && h > 0 && w > 0, op, ": expected 1 to 4 channels and a non-empty image, got ",
           image.describe());
  StridedImage s;
  s.t = to_dtype(image.detach(), DType::f32);  // float32 read in place; a float64 image is converted once
  s.base = s.t.data<float>();
  s.sc = s.t.strides()[0], s.sy = s.t.strides()[1], s.sx = s.t.strides()[2];
  return s;
}

// Checks a [C, H, W] floating tensor and returns it as float32 interleaved [H, W, C] (OIIO's layout).
std::vector<float> to_interleaved(const Tensor& image, const char* op, int64_t& c, int64_t& h, int64_t& w) {
  const StridedImage s = strided_image(image, op, c, h, w);
  std::vector<float> hwc(static_cast<size_t>(c * h * w));
  size_t i = 0;
  for (int64_t y = 0; y < h; ++y)
    for (int64_t x = 0; x < w; ++x)
      for (int64_t k = 0; k < c; ++k) hwc[i++] = s.at(k, y, x);
  return hwc;
}

Tensor from_interleaved(const std::vector<float>& hwc, int64_t c, int64_t h, int64_t w) {
  std::vector<float> chw(hwc.size());
  for (int64_t k = 0; k < c; ++k)
    for (int64_t i = 0; i < h * w; ++i) chw[static_cast<size_t>(k * h * w + i)] = hwc[static_cast<size_t>(i * c + k)];
  return Tensor::from_vector(chw, {c, h, w});
}

// Applies the colour transfer to the colour channels of an interleaved buffer.
void transcode_colour(std::vector<float>& hwc, int64_t c, ColorEncoding from, ColorEncoding to) {
  if (from == to) return;
  for (size_t i = 0; i < hwc.size(); ++i)
    if (!is_alpha(static_cast<int64_t>(i % static_cast<size_t>(c)), c))
      hwc[i] = static_cast<float>(transcode(hwc[i], from, to));
}

}  // namespace

ImageInfo probe_image(const fs::path& path) { return info_of(*open_input(path, "probe_image")); }

Tensor read_image(const fs::path& path, const ImageReadOptions& opt) {
  auto in = open_input(path, "read_image");
  const OIIO::ImageSpec spec = in->spec();
  const int64_t c = spec.nchannels, h = spec.height, w = spec.width;
  HF_CHECK(opt.channels <= 0 || c == opt.channels, "read_image: ", quoted(path), ": expected ", opt.channels,
           " channel(s), the file has ", c);
  HF_CHECK((opt.width <= 0 || w == opt.width) && (opt.height <= 0 || h == opt.height), "read_image: ", quoted(path),
           ": expected a size of ", opt.width > 0 ? std::to_string(opt.width) : std::string("any"), "x",
           opt.height > 0 ? std::to_string(opt.height) : std::string("any"), " (width x height), the file is ", w, "x",
           h);
  if (opt.aspect > 0) {
    const double a = static_cast<double>(w) / static_cast<double>(h);
    HF_CHECK(std::abs(a - opt.aspect) <= 1e-6 * opt.aspect, "read_image: ", quoted(path),
             ": expected an aspect ratio (width / height) of ", opt.aspect, ", the file is ", w, "x", h, " (", a, ")");
  }
  const size_t n = static_cast<size_t>(c * h * w);
  std::vector<float> hwc(n);
  // 8/16-bit codes are read as integers and divided here, so that code k gives exactly float(k) / (2^bits - 1).
  const bool u8 = spec.format == OIIO::TypeDesc::UINT8, u16 = spec.format == OIIO::TypeDesc::UINT16;
  std::vector<uint8_t> c8(u8 ? n : 0);
  std::vector<uint16_t> c16(u16 ? n : 0);
  void* buffer = u8 ? static_cast<void*>(c8.data()) : u16 ? static_cast<void*>(c16.data()) : hwc.data();
  const OIIO::TypeDesc type = u8 ? OIIO::TypeDesc::UINT8 : u16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::FLOAT;
  bool decoded = false;
  {
    QuietStderr quiet;
    decoded = in->read_image(0, 0, 0, static_cast<int>(c), type, buffer);
  }
  if (!decoded)
    HF_FAIL("read_image: ", quoted(path), ": cannot decode its pixels (", one_line(in->geterror()), ")");
  // libjpeg and libtiff fill what a truncated file lacks and report it only as a message: that is a failure too.
  if (const std::string late = in->geterror(); !late.empty())
    HF_FAIL("read_image: ", quoted(path), ": the file is truncated or corrupt (", one_line(late), ")");
  in->close();
  if (u8) {
    // 256 codes: one table per channel kind instead of a pow per pixel (same values as transcode_colour).
    float colour[256], plain[256];
    for (int k = 0; k < 256; ++k) {
      plain[k] = static_cast<float>(k) / 255.0f;
      colour[k] = static_cast<float>(transcode(plain[k], opt.file, opt.tensor));
    }
    for (size_t i = 0; i < n; ++i)
      hwc[i] = (is_alpha(static_cast<int64_t>(i % static_cast<size_t>(c)), c) ? plain : colour)[c8[i]];
    return from_interleaved(hwc, c, h, w);
  }
  if (u16)
    for (size_t i = 0; i < n; ++i) hwc[i] = static_cast<float>(c16[i]) / 65535.0f;
  transcode_colour(hwc, c, opt.file, opt.tensor);
  return from_interleaved(hwc, c, h, w);
}

void write_image(const fs::path& path, const Tensor& image, const ImageWriteOptions& opt) {
  int64_t c = 0, h = 0, w = 0;
  const StridedImage src = strided_image(image, "write_image", c, h, w);
  const std::string ext = lower_extension(path);
  const bool png = ext == ".png", jpeg = ext == ".jpg" || ext == ".jpeg", exr = ext == ".exr",
             tiff = ext == ".tif" || ext == ".tiff";
  HF_CHECK(png || jpeg || exr || tiff, "write_image: ", quoted(path),
           ": unsupported extension (expected .png, .exr, .jpg/.jpeg or .tif/.tiff)");
  PixelFormat fmt = opt.format;
  if (fmt == PixelFormat::automatic) {
    if (exr) fmt = PixelFormat::half;
    else if (jpeg || opt.file == ColorEncoding::srgb) fmt = PixelFormat::uint8;
    else fmt = PixelFormat::uint16;
  }
  const bool integer = fmt == PixelFormat::uint8 || fmt == PixelFormat::uint16;
  HF_CHECK(!(png && !integer) && !(jpeg && fmt != PixelFormat::uint8) && !(exr && integer), "write_image: ",
           quoted(path), ": this format cannot store the requested sample type (PNG: 8/16-bit, JPEG: 8-bit, EXR: "
           "half/float, TIFF: any)");
  HF_CHECK(!jpeg || c == 1 || c == 3, "write_image: ", quoted(path), ": JPEG holds 1 or 3 channels, the image has ", c);
  HF_CHECK(opt.jpeg_quality >= 1 && opt.jpeg_quality <= 100, "write_image: ", quoted(path),
           ": jpeg_quality must be in 1..100, got ", opt.jpeg_quality);
  std::error_code ec;
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  HF_CHECK(fs::is_directory(folder, ec), "write_image: ", quoted(path), ": the folder ", quoted(folder),
           " does not exist");
  if (integer)  // before any file exists: a failed write leaves nothing
    for (int64_t y = 0; y < h; ++y)
      for (int64_t x = 0; x < w; ++x)
        for (int64_t k = 0; k < c; ++k)
          if (const float v = src.at(k, y, x); !std::isfinite(v))
            HF_FAIL("write_image: ", quoted(path), ": non-finite value ", v, " at channel ", k, ", row ", y,
                    ", column ", x, " (integer formats need values in [0,1])");

  const OIIO::TypeDesc stored = fmt == PixelFormat::uint8    ? OIIO::TypeDesc::UINT8
                                : fmt == PixelFormat::uint16 ? OIIO::TypeDesc::UINT16
                                : fmt == PixelFormat::half   ? OIIO::TypeDesc::HALF
                                                             : OIIO::TypeDesc::FLOAT;
  OIIO::ImageSpec spec(static_cast<int>(w), static_cast<int>(h), static_cast<int>(c), stored);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // our alpha is straight: the writer must not un-premultiply
  if (jpeg) spec.attribute("Compression", detail::concat("jpeg:", opt.jpeg_quality));
  if (exr) spec.attribute("DateTime", "");  // OIIO stamps EXRs with the current time otherwise: same pixels, other bytes

  const fs::path tmp = temp_sibling(path);
  auto fail = [&](const auto&... what) {
    const std::string message = with_write_reason(detail::concat("write_image: ", quoted(path), ": ", what...), folder);
    fs::remove(tmp, ec);
    throw Error(message);
  };
  {
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) fail("no writer for this format (", one_line(OIIO::geterror()), ")");
    if (!out->open(tmp.string(), spec)) fail("cannot open for writing (", one_line(out->geterror()), ")");
    // Strips of rows, each interleaved, transcoded and quantised from the tensor in place: the writer never holds a
    // copy of the whole image (OIIO's PNG writer alone would copy all of it again to byte-swap 16-bit samples).
    const int64_t rows = std::max<int64_t>(1, kWriteStripValues / (w * c));
    std::vector<float> f32(static_cast<size_t>(std::min(rows, h) * w * c));
    std::vector<uint16_t> q16(fmt == PixelFormat::uint16 ? f32.size() : 0);
    std::vector<uint8_t> q8(fmt == PixelFormat::uint8 ? f32.size() : 0);
    const double maxv = fmt == PixelFormat::uint8 ? 255.0 : 65535.0;
    for (int64_t y0 = 0; y0 < h; y0 += rows) {
      const int64_t y1 = std::min(h, y0 + rows);
      size_t i = 0;
      for (int64_t y = y0; y < y1; ++y)
        for (int64_t x = 0; x < w; ++x)
          for (int64_t k = 0; k < c; ++k, ++i) {
            float v = src.at(k, y, x);
            if (!is_alpha(k, c)) v = static_cast<float>(transcode(v, opt.tensor, opt.file));
            f32[i] = v;
          }
      const void* data = f32.data();
      OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT;
      if (integer) {
        // Clamp then round to nearest: the inverse of the reader's v / maxv up to half a step.
        for (size_t j = 0; j < i; ++j) {
          const double s = std::nearbyint(std::clamp(static_cast<double>(f32[j]), 0.0, 1.0) * maxv);
          if (fmt == PixelFormat::uint8) q8[j] = static_cast<uint8_t>(s); else q16[j] = static_cast<uint16_t>(s);
        }
        type = stored;
        data = fmt == PixelFormat::uint8 ? static_cast<const void*>(q8.data()) : static_cast<const void*>(q16.data());
      }
      if (!out->write_scanlines(static_cast<int>(y0), static_cast<int>(y1), 0, type, data))
        fail("cannot write the pixels (", one_line(out->geterror()), ")");
    }
    if (!out->close()) fail("cannot finish the file (", one_line(out->geterror()), ")");
  }
  fs::rename(tmp, path, ec);
  if (ec) fail("cannot rename the temporary file ", quoted(tmp), " over it (", ec.message(), ")");
}

Tensor resize_image(const Tensor& image, int64_t width, int64_t height, const std::string& filter,
                    ColorEncoding encoding) {
  int64_t c = 0, h = 0, w = 0;
  std::vector<float> hwc = to_interleaved(image, "resize_image", c, h, w);
  HF_CHECK(width > 0 && height > 0, "resize_image: expected a positive target size, got ", width, "x", height);
  bool known = false;
  std::string names;
  for (int i = 0; i < OIIO::Filter2D::num_filters(); ++i) {
    const OIIO::FilterDesc& d = OIIO::Filter2D::get_filterdesc(i);
    known = known || filter == d.name;
    if (i) names += ", ";
    names += d.name;
  }
  HF_CHECK(known, "resize_image: unknown filter '", filter, "' (OpenImageIO knows: ", names, ")");
  // Filtering averages light, so sRGB-encoded colour is decoded first and re-encoded after.
  transcode_colour(hwc, c, encoding, ColorEncoding::linear);
  const OIIO::ImageSpec src_spec(static_cast<int>(w), static_cast<int>(h), static_cast<int>(c), OIIO::TypeDesc::FLOAT);
  const OIIO::ImageBuf src(src_spec, hwc.data());
  OIIO::ImageBuf dst(
      OIIO::ImageSpec(static_cast<int>(width), static_cast<int>(height), static_cast<int>(c), OIIO::TypeDesc::FLOAT));
  if (!OIIO::ImageBufAlgo::resize(dst, src, filter))
    HF_FAIL("resize_image: OpenImageIO failed to resize ", image.describe(), " to ", width, "x", height, " (",
            one_line(dst.geterror()), ")");
  std::vector<float> out(static_cast<size_t>(c * width * height));
  if (!dst.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, out.data()))
    HF_FAIL("resize_image: cannot fetch the resized pixels (", one_line(dst.geterror()), ")");
  transcode_colour(out, c, ColorEncoding::linear, encoding);
  return from_interleaved(out, c, height, width);
}

}  // namespace hf::io
