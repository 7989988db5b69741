// Image I/O: round trips per format, the sRGB transfer, resizing, and the errors that name the file.
#include "framework/io/image/image.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include <unistd.h>

#include "framework/core/error.h"
#include "framework/ops/shape.h"
#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"

namespace hf::io {
namespace {
namespace fs = std::filesystem;

class ImageIO : public test::TempDirTest {
 protected:
  fs::path path(const std::string& name) const { return dir_ / name; }
  // Files in the folder other than the ones the test wrote on purpose (temporaries left behind).
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

// A [c, h, w] tensor whose values are k / levels for pseudo-random integers k (exactly representable codes).
Tensor quantised(int64_t c, int64_t h, int64_t w, int levels, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> code(0, levels);
  std::vector<float> v(static_cast<size_t>(c * h * w));
  for (auto& x : v) x = static_cast<float>(code(rng)) / static_cast<float>(levels);
  return Tensor::from_vector(v, {c, h, w});
}

Tensor uniform(int64_t c, int64_t h, int64_t w, float lo, float hi, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(lo, hi);
  std::vector<float> v(static_cast<size_t>(c * h * w));
  for (auto& x : v) x = d(rng);
  return Tensor::from_vector(v, {c, h, w});
}

double max_abs_diff(const Tensor& a, const Tensor& b) {
  EXPECT_EQ(a.shape(), b.shape());
  const auto x = a.to_double_vector(), y = b.to_double_vector();
  double m = 0;
  for (size_t i = 0; i < x.size() && i < y.size(); ++i) m = std::max(m, std::abs(x[i] - y[i]));
  return m;
}

void expect_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected an hf::Error containing '" << parts.front() << "'";
  } catch (const Error& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << "\n  lacks: " << p;
  }
}

TEST_F(ImageIO, Png8BitRoundTripIsExact) {
  const Tensor img = quantised(3, 5, 7, 255, 1);
  write_image(path("a.png"), img, {.format = PixelFormat::uint8});
  const ImageInfo info = probe_image(path("a.png"));
  EXPECT_EQ(info.width, 7);
  EXPECT_EQ(info.height, 5);
  EXPECT_EQ(info.channels, 3);
  EXPECT_EQ(info.format, "png");
  EXPECT_EQ(info.pixel_type, "uint8");
  const Tensor back = read_image(path("a.png"), {.channels = 3, .width = 7, .height = 5});
  EXPECT_EQ(back.dtype(), DType::f32);
  EXPECT_EQ(back.to_vector<float>(), img.to_vector<float>());
  // Arbitrary values land within half a quantisation step; out-of-range values clamp.
  Tensor any = uniform(1, 4, 4, -0.2f, 1.2f, 2);
  write_image(path("b.png"), any, {.format = PixelFormat::uint8});
  const auto got = read_image(path("b.png")).to_double_vector(), want = any.to_double_vector();
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], std::clamp(want[i], 0.0, 1.0), 0.5 / 255 + 1e-7);
  EXPECT_EQ(listing(), (std::vector<std::string>{"a.png", "b.png"}));  // no temporaries left
}

TEST_F(ImageIO, Png16BitRoundTripIsExactAndIsTheDataMapDefault) {
  const Tensor img = quantised(1, 6, 4, 65535, 3);
  write_image(path("h.png"), img);  // linear data map: 16-bit by default
  EXPECT_EQ(probe_image(path("h.png")).pixel_type, "uint16");
  EXPECT_EQ(read_image(path("h.png"), {.channels = 1}).to_vector<float>(), img.to_vector<float>());
  const Tensor rgba = quantised(4, 3, 3, 65535, 4);
  write_image(path("n.png"), rgba);
  EXPECT_EQ(read_image(path("n.png")).to_vector<float>(), rgba.to_vector<float>());
  // A colour map (sRGB file) defaults to 8-bit.
  write_image(path("c.png"), quantised(3, 2, 2, 255, 5), {.tensor = ColorEncoding::srgb, .file = ColorEncoding::srgb});
  EXPECT_EQ(probe_image(path("c.png")).pixel_type, "uint8");
}

TEST_F(ImageIO, AlphaIsStraightAndNeverSrgbConverted) {
  // Colour under zero alpha survives (no premultiplication), and alpha is linear even in an sRGB file.
  const Tensor img = Tensor::from_vector<float>({0.8f, 0.2f, 0.6f, 0.4f, 0.0f, 1.0f, 0.0f, 0.5f}, {4, 1, 2});
  write_image(path("a.png"), img,
              {.tensor = ColorEncoding::linear, .file = ColorEncoding::srgb, .format = PixelFormat::uint16});
  const Tensor raw = read_image(path("a.png"), {.file = ColorEncoding::srgb, .tensor = ColorEncoding::srgb});
  const auto r = raw.to_double_vector();
  EXPECT_NEAR(r[0], linear_to_srgb(0.8), 0.5 / 65535 + 1e-7);
  EXPECT_NEAR(r[6], 0.0, 1e-9);  // alpha of pixel 0, stored linearly
  EXPECT_NEAR(r[7], 0.5, 0.5 / 65535 + 1e-7);
  const Tensor lin = read_image(path("a.png"), {.file = ColorEncoding::srgb, .tensor = ColorEncoding::linear});
  EXPECT_LT(max_abs_diff(lin, img), 1e-4);
}

TEST_F(ImageIO, ExrHalfAndFloatRoundTrips) {
  const Tensor img = uniform(3, 4, 5, -2.0f, 8.0f, 6);  // HDR and negative values are kept
  write_image(path("f.exr"), img, {.format = PixelFormat::float32});
  EXPECT_EQ(probe_image(path("f.exr")).pixel_type, "float");
  EXPECT_EQ(probe_image(path("f.exr")).format, "openexr");
  EXPECT_EQ(read_image(path("f.exr")).to_vector<float>(), img.to_vector<float>());
  write_image(path("h.exr"), img);  // half by default
  EXPECT_EQ(probe_image(path("h.exr")).pixel_type, "half");
  const auto got = read_image(path("h.exr")).to_double_vector(), want = img.to_double_vector();
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], std::abs(want[i]) * 1e-3 + 1e-4);
  const Tensor exact = Tensor::from_vector<float>({0.5f, 0.25f, 3.0f, -1.0f}, {1, 2, 2});  // representable in half
  write_image(path("e.exr"), exact);
  EXPECT_EQ(read_image(path("e.exr")).to_vector<float>(), exact.to_vector<float>());
}

TEST_F(ImageIO, JpegIsWithinTolerance) {
  std::vector<float> v;
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) v.push_back(0.2f + 0.6f * static_cast<float>(x + y + 4 * c) / 40.0f);
  const Tensor img = Tensor::from_vector(v, {3, 16, 16});
  write_image(path("c.jpg"), img, {.tensor = ColorEncoding::srgb, .file = ColorEncoding::srgb});
  EXPECT_EQ(probe_image(path("c.jpg")).format, "jpeg");
  EXPECT_LT(max_abs_diff(read_image(path("c.jpg"), {.channels = 3}), img), 0.03);
}

TEST_F(ImageIO, TiffRoundTrips) {
  const Tensor img = quantised(3, 3, 4, 65535, 7);
  write_image(path("a.tif"), img);
  EXPECT_EQ(probe_image(path("a.tif")).pixel_type, "uint16");
  EXPECT_EQ(read_image(path("a.tif")).to_vector<float>(), img.to_vector<float>());
  const Tensor f = uniform(2, 3, 3, -1.0f, 4.0f, 8);
  write_image(path("b.tiff"), f, {.format = PixelFormat::float32});
  EXPECT_EQ(read_image(path("b.tiff")).to_vector<float>(), f.to_vector<float>());
}

TEST_F(ImageIO, ViewsAndImagesOfSeveralStripsWriteWhole) {
  // 3 x 200 x 512 is more than one write strip (2^18 values, 170 rows here): every strip lands in its rows.
  const Tensor img = quantised(3, 200, 512, 65535, 11);
  write_image(path("tall.png"), img);
  EXPECT_EQ(read_image(path("tall.png")).to_vector<float>(), img.to_vector<float>());
  write_image(path("tall.exr"), img, {.format = PixelFormat::float32});
  EXPECT_EQ(read_image(path("tall.exr")).to_vector<float>(), img.to_vector<float>());
  // A strided view (every other row, transposed) is written as its contiguous copy is, in every format.
  const Tensor view = permute(slice(img, 1, 0, 200, 2), {0, 2, 1});
  ASSERT_FALSE(view.is_contiguous());
  const Tensor copy = view.contiguous_copy();
  for (const char* f : {"v.png", "v.tif", "v.exr", "v.jpg"}) {
    SCOPED_TRACE(f);
    const ImageWriteOptions o{.tensor = ColorEncoding::srgb, .file = ColorEncoding::srgb,
                              .format = std::string(f) == "v.exr" ? PixelFormat::float32 : PixelFormat::automatic};
    write_image(path(std::string("view_") + f), view, o);
    write_image(path(std::string("copy_") + f), copy, o);
    EXPECT_EQ(read_image(path(std::string("view_") + f)).to_vector<float>(),
              read_image(path(std::string("copy_") + f)).to_vector<float>());
  }
  // The 8-bit sRGB file holds the copy's values quantised.
  EXPECT_LT(max_abs_diff(read_image(path("view_v.png")), copy), 0.5 / 255 + 1e-6);
}

TEST_F(ImageIO, SrgbTransferMatchesTheFormula) {
  EXPECT_EQ(srgb_to_linear(0.0), 0.0);
  EXPECT_DOUBLE_EQ(srgb_to_linear(1.0), 1.0);
  EXPECT_DOUBLE_EQ(srgb_to_linear(0.04045), 0.04045 / 12.92);
  EXPECT_NEAR(srgb_to_linear(0.5), 0.21404114048223255, 1e-15);
  EXPECT_DOUBLE_EQ(linear_to_srgb(0.0031308), 12.92 * 0.0031308);
  EXPECT_NEAR(linear_to_srgb(0.18), 0.46135612950044164, 1e-15);
  for (double x : {0.001, 0.02, 0.3, 0.7, 0.99}) EXPECT_NEAR(linear_to_srgb(srgb_to_linear(x)), x, 1e-12);

  // Reading decodes 8-bit codes with the formula; writing linear into an sRGB file encodes and rounds.
  const Tensor codes = Tensor::from_vector<float>({0.0f, 10 / 255.0f, 128 / 255.0f, 1.0f}, {1, 2, 2});
  write_image(path("s.png"), codes, {.tensor = ColorEncoding::srgb, .file = ColorEncoding::srgb});
  const ImageReadOptions decode{.file = ColorEncoding::srgb, .tensor = ColorEncoding::linear};
  const ImageReadOptions keep{.file = ColorEncoding::srgb, .tensor = ColorEncoding::srgb};
  const auto lin = read_image(path("s.png"), decode).to_double_vector();
  const auto kept = read_image(path("s.png"), keep).to_double_vector();
  const double want_codes[] = {0, 10, 128, 255};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(lin[i], srgb_to_linear(want_codes[i] / 255), 1e-7);
    EXPECT_NEAR(kept[i], want_codes[i] / 255, 1e-7);
  }
  const Tensor linear = Tensor::from_vector<float>({0.0f, 0.001f, 0.18f, 0.5f}, {1, 2, 2});
  write_image(path("l.png"), linear, {.tensor = ColorEncoding::linear, .file = ColorEncoding::srgb});
  const auto stored = read_image(path("l.png"), keep).to_double_vector();
  const double in[] = {0.0, 0.001, 0.18, 0.5};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(stored[i], std::nearbyint(linear_to_srgb(in[i]) * 255) / 255, 1e-7);
}

TEST_F(ImageIO, ResizeKeepsConstantsAndAveragesInLinearLight) {
  const Tensor flat = Tensor::full({3, 8, 12}, 0.37);
  for (const char* filter : {"lanczos3", "box", "gaussian", "triangle"}) {
    for (ColorEncoding enc : {ColorEncoding::linear, ColorEncoding::srgb}) {
      const Tensor r = resize_image(flat, 5, 3, filter, enc);
      EXPECT_EQ(r.shape(), (Shape{3, 3, 5})) << filter;
      EXPECT_LT(max_abs_diff(r, Tensor::full({3, 3, 5}, 0.37)), 1e-5) << filter;
      EXPECT_EQ(resize_image(flat, 24, 16, filter, enc).shape(), (Shape{3, 16, 24})) << filter;
    }
  }
  // Black and white halves averaged to one pixel: linear 0.5, which is sRGB 0.735, not the encoded mean 0.5.
  const Tensor bw = Tensor::from_vector<float>({0, 1, 0, 1}, {1, 2, 2});
  EXPECT_NEAR(resize_image(bw, 1, 1, "box", ColorEncoding::linear).item(), 0.5, 1e-6);
  EXPECT_NEAR(resize_image(bw, 1, 1, "box", ColorEncoding::srgb).item(), linear_to_srgb(0.5), 1e-5);
  expect_error([&] { resize_image(flat, 4, 4, "nearest-ish"); },
               {"resize_image", "unknown filter 'nearest-ish'", "lanczos3"});
  expect_error([&] { resize_image(flat, 0, 4); }, {"resize_image", "positive target size"});
  expect_error([&] { resize_image(Tensor::zeros({8, 8}), 4, 4); }, {"resize_image", "float32[8,8]"});
}

TEST_F(ImageIO, BadInputsNameTheFile) {
  write_image(path("rgb.png"), quantised(3, 4, 8, 255, 9));
  const std::string f = path("rgb.png").string();
  expect_error([&] { read_image(path("missing.png")); }, {"read_image", "missing.png", "no such file"});
  expect_error([&] { read_image(path("rgb.png"), {.channels = 1}); }, {f, "expected 1 channel(s), the file has 3"});
  expect_error([&] { read_image(path("rgb.png"), {.aspect = 1.0}); }, {f, "aspect ratio", "8x4"});
  expect_error([&] { read_image(path("rgb.png"), {.width = 8, .height = 8}); },
               {f, "expected a size of 8x8", "the file is 8x4"});
  {
    std::ofstream(path("garbage.png"), std::ios::binary) << "this is not an image at all, just some bytes\n";
  }
  expect_error([&] { read_image(path("garbage.png")); }, {"garbage.png", "cannot read it as an image"});
  {  // a PNG cut in half: the header reads, the pixels do not
    std::ifstream in(path("rgb.png"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(path("cut.png"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  expect_error([&] { read_image(path("cut.png")); }, {"cut.png"});
  fs::create_directories(path("folder.png"));
  expect_error([&] { read_image(path("folder.png")); }, {"folder.png", "not a regular file"});

  const Tensor rgba = quantised(4, 2, 2, 255, 10);
  expect_error([&] { write_image(path("x.bmp"), rgba); }, {"x.bmp", "unsupported extension"});
  expect_error([&] { write_image(path("x.jpg"), rgba); }, {"x.jpg", "JPEG holds 1 or 3 channels"});
  expect_error([&] { write_image(path("x.jpg"), quantised(3, 2, 2, 255, 1), {.format = PixelFormat::uint16}); },
               {"x.jpg", "sample type"});
  expect_error([&] { write_image(path("x.png"), rgba, {.format = PixelFormat::half}); }, {"x.png", "sample type"});
  expect_error([&] { write_image(path("x.exr"), rgba, {.format = PixelFormat::uint8}); }, {"x.exr", "sample type"});
  expect_error([&] { write_image(path("no/such/x.png"), rgba); }, {"x.png", "does not exist"});
  expect_error([&] { write_image(path("x.png"), Tensor::zeros({5, 2, 2})); }, {"write_image", "float32[5,2,2]"});
  expect_error([&] { write_image(path("x.png"), Tensor::zeros({2, 2})); }, {"write_image", "[C, H, W]"});
  // A failed write leaves the previous file intact and no temporary behind.
  Tensor nan = Tensor::full({3, 4, 8}, 0.5);
  nan.data<float>()[3 * 4 * 8 - 1] = std::nanf("");
  expect_error([&] { write_image(path("rgb.png"), nan); }, {f, "non-finite", "channel 2, row 3, column 7"});
  EXPECT_EQ(read_image(path("rgb.png")).to_vector<float>(), quantised(3, 4, 8, 255, 9).to_vector<float>());
  EXPECT_EQ(listing(), (std::vector<std::string>{"cut.png", "folder.png", "garbage.png", "rgb.png"}));
}

TEST_F(ImageIO, ReadsTheSharedScanTextures) {
  HF_REQUIRE_SHARED(shared);
  const fs::path col = shared / "data" / "lee-perry-smith" / "Map-COL.jpg";
  if (!fs::exists(col)) GTEST_SKIP() << col << " not found";
  const ImageInfo info = probe_image(col);
  EXPECT_EQ(info.width, 1024);
  EXPECT_EQ(info.height, 1024);
  const Tensor img =
      read_image(col, {.file = ColorEncoding::srgb, .tensor = ColorEncoding::linear, .channels = 3, .aspect = 1.0});
  EXPECT_EQ(img.shape(), (Shape{3, 1024, 1024}));
}

}  // namespace
}  // namespace hf::io
