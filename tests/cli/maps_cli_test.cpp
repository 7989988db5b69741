// headforge maps (issue 12; spec §6.2, §1.3, §1.4): FFT normals of an analytic displacement match the analytic
// normals (any image size, both conventions, EXR raw and PNG (n + 1) / 2); integrate after normals recovers the
// displacement up to a constant; sobel and ica give what prepare's functions give; bad input exits 1 writing nothing,
// bad options exit 2.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "datasets/prepare/sobel.h"
#include "datasets/prepare/tsumura_ica.h"
#include "framework/io/image/image.h"
#include "tests/support/cli_run.h"
#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"

namespace hf {
namespace {

namespace fs = std::filesystem;

class MapsCliTest : public test::TempDirTest {
 protected:
  test::CliResult maps(const std::string& args) const { return test::run_headforge("maps " + args, dir_); }
  void write_float(const std::string& name, const Tensor& t) const {
    io::write_image(dir_ / name, t, {.format = io::PixelFormat::float32});
  }
  Tensor read(const std::string& name) const { return io::read_image(dir_ / name); }
};

constexpr int64_t kH = 24, kW = 40;
const double kPi = std::acos(-1.0);

// d = A cos(pi k (c + 1/2) / W) + B cos(pi m (r + 1/2) / H): its mirror extension is smooth and periodic, so the
// spectral derivative is exact.
Tensor analytic_displacement(double A, int k, double B, int m) {
  Tensor d = Tensor::empty({1, kH, kW});
  float* p = d.data<float>();
  for (int64_t r = 0; r < kH; ++r)
    for (int64_t c = 0; c < kW; ++c)
      p[r * kW + c] = static_cast<float>(A * std::cos(kPi * k * (c + 0.5) / kW) + B * std::cos(kPi * m * (r + 0.5) / kH));
  return d;
}

std::vector<double> analytic_normals(double A, int k, double B, int m, double s, bool directx) {
  std::vector<double> n(static_cast<size_t>(3 * kH * kW));
  for (int64_t r = 0; r < kH; ++r)
    for (int64_t c = 0; c < kW; ++c) {
      const double dx = -A * kPi * k / kW * std::sin(kPi * k * (c + 0.5) / kW);
      const double drow = -B * kPi * m / kH * std::sin(kPi * m * (r + 0.5) / kH);
      const double dy = -drow;  // y upwards, against the row index
      const double nx = -s * dx, ny = -s * dy, len = std::sqrt(nx * nx + ny * ny + 1);
      const size_t i = static_cast<size_t>(r * kW + c), hw = static_cast<size_t>(kH * kW);
      n[i] = nx / len;
      n[hw + i] = (directx ? -ny : ny) / len;
      n[2 * hw + i] = 1 / len;
    }
  return n;
}

TEST_F(MapsCliTest, FftNormalsOfAnAnalyticDisplacementMatchTheAnalyticNormals) {
  write_float("d.exr", analytic_displacement(2.0, 3, 1.5, 2));
  ASSERT_EQ(maps("normals --in d.exr --out n.exr --strength 0.7").code, 0);
  test::expect_near(read("n.exr").to_double_vector(), analytic_normals(2.0, 3, 1.5, 2, 0.7, false), 1e-5);
  ASSERT_EQ(maps("normals --in d.exr --out dx.exr --strength 0.7 --convention directx").code, 0);
  test::expect_near(read("dx.exr").to_double_vector(), analytic_normals(2.0, 3, 1.5, 2, 0.7, true), 1e-5);
  // PNG: (n + 1) / 2 in 16 bits.
  ASSERT_EQ(maps("normals --in d.exr --out n.png --strength 0.7").code, 0);
  std::vector<double> want = analytic_normals(2.0, 3, 1.5, 2, 0.7, false);
  for (double& v : want) v = 0.5 * (v + 1);
  test::expect_near(read("n.png").to_double_vector(), want, 1.0 / 65535);
  EXPECT_EQ(io::probe_image(dir_ / "n.png").pixel_type, "uint16");
}

TEST_F(MapsCliTest, IntegrateAfterNormalsRecoversTheDisplacementUpToAConstant) {
  // A smooth field with a bump that is not band-limited, plus an offset integration cannot see.
  Tensor d = analytic_displacement(1.0, 2, 0.5, 3);
  float* p = d.data<float>();
  for (int64_t r = 0; r < kH; ++r)
    for (int64_t c = 0; c < kW; ++c)
      p[r * kW + c] += static_cast<float>(3.0 * std::exp(-((r - 9.0) * (r - 9.0) + (c - 25.0) * (c - 25.0)) / 18.0) + 7);
  write_float("d.exr", d);
  for (const char* conv : {"opengl", "directx"}) {
    SCOPED_TRACE(conv);
    const std::string c = std::string(" --convention ") + conv;
    ASSERT_EQ(maps("normals --in d.exr --out n.exr --strength 2" + c).code, 0);
    const test::CliResult r = maps("integrate --in n.exr --out back.exr --strength 2" + c);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<double> got = read("back.exr").to_double_vector(), want = d.to_double_vector();
    double mg = 0, mw = 0;
    for (size_t i = 0; i < got.size(); ++i) mg += got[i], mw += want[i];
    mg /= static_cast<double>(got.size());
    mw /= static_cast<double>(got.size());
    EXPECT_NEAR(mg, 0.0, 1e-4);  // zero mean
    for (size_t i = 0; i < got.size(); ++i) ASSERT_NEAR(got[i], want[i] - mw, 2e-3) << "texel " << i;
  }
  // Through a 16-bit PNG the round trip holds to the quantisation.
  ASSERT_EQ(maps("normals --in d.exr --out n.png --strength 2").code, 0);
  ASSERT_EQ(maps("integrate --in n.png --out back.exr --strength 2").code, 0);
  const std::vector<double> got = read("back.exr").to_double_vector(), want = d.to_double_vector();
  double mw = 0;
  for (double v : want) mw += v;
  mw /= static_cast<double>(want.size());
  for (size_t i = 0; i < got.size(); ++i) ASSERT_NEAR(got[i], want[i] - mw, 2e-2) << "texel " << i;
}

TEST_F(MapsCliTest, SobelAndIcaGiveWhatPrepareComputes) {
  // A vertical step edge in a colour image: H only along the edge.
  Tensor img = Tensor::zeros({3, 16, 20});
  float* p = img.data<float>();
  for (int64_t ch = 0; ch < 3; ++ch)
    for (int64_t r = 0; r < 16; ++r)
      for (int64_t c = 10; c < 20; ++c) p[(ch * 16 + r) * 20 + c] = 0.2f + 0.2f * static_cast<float>(ch);
  io::write_image(dir_ / "img.png", img, {.format = io::PixelFormat::uint16});
  ASSERT_EQ(maps("sobel --in img.png --out h.png --scale 2").code, 0);
  const Tensor stored = io::read_image(dir_ / "img.png");
  const Tensor want = data::normalise_high_frequency(data::sobel_magnitude(data::luminance(stored)), 2.0);
  const std::vector<double> h = read("h.png").to_double_vector();
  test::expect_near(h, want.to_double_vector(), 1.0 / 65535);
  for (int64_t r = 0; r < 16; ++r)
    for (int64_t c = 0; c < 20; ++c)
      if (c < 9 || c > 10) {
        EXPECT_EQ(h[static_cast<size_t>(r * 20 + c)], 0.0) << r << ", " << c;
      }
  // ICA: a two-pigment albedo; the tool's M is the function's on the same linear colours.
  Tensor alb = Tensor::empty({3, 12, 12});
  float* a = alb.data<float>();
  Generator gen(4);
  for (int64_t i = 0; i < 144; ++i) {
    const double m = 0.5 + gen.uniform(), hb = 0.2 + 0.5 * gen.uniform();
    const double od[3] = {0.3 * m + 0.1 * hb + 0.05, 0.5 * m + 0.6 * hb + 0.1, 0.8 * m + 0.2 * hb + 0.2};
    for (int ch = 0; ch < 3; ++ch) a[ch * 144 + i] = static_cast<float>(io::linear_to_srgb(std::exp(-od[ch])));
  }
  io::write_image(dir_ / "alb.png", alb, {.format = io::PixelFormat::uint16});
  const test::CliResult r = maps("ica --in alb.png --out m.exr");
  ASSERT_EQ(r.code, 0) << r.err;
  const Tensor lin = io::read_image(dir_ / "alb.png", {.file = io::ColorEncoding::srgb, .tensor = io::ColorEncoding::linear});
  const data::TsumuraIca ica = data::fit_tsumura_ica({lin}, {}, 0);
  test::expect_near(read("m.exr").to_double_vector(), data::melanin_hemoglobin_map(ica, lin).to_double_vector(), 1e-6);
}

TEST_F(MapsCliTest, BadInputExits1WritingNothingAndBadOptionsExit2) {
  test::CliResult r = maps("normals --in missing.exr --out n.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing.exr"), std::string::npos) << r.err;
  { std::ofstream(dir_ / "garbage.exr") << "not an image"; }
  r = maps("integrate --in garbage.exr --out d.exr");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("garbage.exr"), std::string::npos) << r.err;
  write_float("d.exr", analytic_displacement(1, 1, 1, 1));
  EXPECT_EQ(maps("normals --in d.exr --out n.png --convention up").code, 2);
  EXPECT_EQ(maps("normals --in d.exr --out n.png --strength -1").code, 2);
  EXPECT_EQ(maps("normals --in d.exr").code, 2);
  EXPECT_EQ(maps("integrate --in d.exr --out d.png").code, 2);
  EXPECT_EQ(maps("").code, 2);
  r = maps("ica --in missing.png --mask m.png --out m.png");
  EXPECT_EQ(r.code, 1);
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir_)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"d.exr", "garbage.exr"}));
}

}  // namespace
}  // namespace hf
