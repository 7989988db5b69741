// headforge maps upscale (issue 13): converted Real-ESRGAN-layout weights (tests/fixtures/superres) on 8/16-bit PNG,
// JPEG and float EXR give the same format and bit depth back at scale x the size, with the values the network gives
// in-process (alpha through the network as grey, back as luma); odd sizes for a x2 network; two networks chain; a
// channel mismatch, a missing input or weights file exit 1 writing nothing, a bad option exits 2.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "framework/io/image/image.h"
#include "framework/ops/arith.h"
#include "framework/ops/concat.h"
#include "framework/ops/shape.h"
#include "models/superres/superres_model.h"
#include "models/superres/tiled_upscale.h"
#include "tests/support/cli_run.h"
#include "tests/support/expect_has.h"
#include "tests/support/fixtures.h"
#include "tests/support/temp_dir.h"

namespace hf {
namespace {

namespace fs = std::filesystem;

const fs::path kSrvgg = test::fixtures_dir() / "superres" / "converted_srvgg_x4.h5";
const fs::path kRrdbX2 = test::fixtures_dir() / "superres" / "converted_rrdbnet_x2.h5";

class MapsUpscaleCliTest : public test::TempDirTest {
 protected:
  test::CliResult upscale(const std::string& args) const { return test::run_headforge("maps upscale " + args, dir_); }
  // The network in-process on a [C, H, W] image.
  static Tensor expected(const fs::path& weights, const Tensor& img) {
    const superres::LoadedSuperres net = superres::load_superres(weights);
    return select(superres::tiled_upscale(*net.G, unsqueeze(img, 0), {.tile = 0, .pad = 0}), 0, 0).contiguous_copy();
  }
  static double max_diff(const Tensor& a, const Tensor& b, bool clamp01) {
    EXPECT_EQ(a.shape(), b.shape());
    const std::vector<float> x = a.contiguous_copy().to_vector<float>(), y = b.contiguous_copy().to_vector<float>();
    double m = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      const double want = clamp01 ? std::clamp(y[i], 0.0f, 1.0f) : y[i];
      m = std::max(m, std::abs(x[i] - want));
    }
    return m;
  }
  static Tensor image(int64_t c, int64_t h, int64_t w) {
    Generator gen(static_cast<uint64_t>(c * 100 + h));
    return Tensor::rand({c, h, w}, gen);
  }
};

TEST_F(MapsUpscaleCliTest, FormatsAndBitDepthsRoundTrip) {
  struct Case {
    const char* in;
    io::PixelFormat format;
    const char* pixel_type;
    double tol;
  };
  for (const Case& c : {Case{"rgb8.png", io::PixelFormat::uint8, "uint8", 0.6 / 255},
                        Case{"rgb16.png", io::PixelFormat::uint16, "uint16", 0.6 / 65535},
                        Case{"rgb.exr", io::PixelFormat::float32, "float", 1e-5},
                        Case{"rgb.tif", io::PixelFormat::uint16, "uint16", 0.6 / 65535}}) {
    SCOPED_TRACE(c.in);
    io::write_image(dir_ / c.in, image(3, 9, 11), {.format = c.format});
    const Tensor stored = io::read_image(dir_ / c.in);
    const std::string out = std::string("up_") + c.in;
    const test::CliResult r = upscale("--weights " + kSrvgg.string() + " --in " + c.in + " --out " + out + " --tile 4");
    ASSERT_EQ(r.code, 0) << r.err;
    const io::ImageInfo info = io::probe_image(dir_ / out);
    EXPECT_EQ(info.width, 44);
    EXPECT_EQ(info.height, 36);
    EXPECT_EQ(info.pixel_type, c.pixel_type);
    // Tiles of 4 with pad 10 cover this network's receptive field (radius 5): equal to the untiled output.
    EXPECT_LE(max_diff(io::read_image(dir_ / out), expected(kSrvgg, stored), c.format != io::PixelFormat::float32),
              c.tol + 1e-6);
  }
  io::write_image(dir_ / "rgb.jpg", image(3, 9, 11), {.format = io::PixelFormat::uint8});
  ASSERT_EQ(upscale("--weights " + kSrvgg.string() + " --in rgb.jpg --out up.jpg").code, 0);
  EXPECT_EQ(io::probe_image(dir_ / "up.jpg").pixel_type, "uint8");
}

TEST_F(MapsUpscaleCliTest, AlphaGoesThroughSeparately) {
  io::write_image(dir_ / "rgba.png", image(4, 8, 8), {.format = io::PixelFormat::uint16});
  const Tensor stored = io::read_image(dir_ / "rgba.png");
  ASSERT_EQ(upscale("--weights " + kSrvgg.string() + " --in rgba.png --out up.png").code, 0);
  const Tensor out = io::read_image(dir_ / "up.png");
  ASSERT_EQ(out.shape(), (Shape{4, 32, 32}));
  const Tensor a = slice(stored, 0, 3, 4).contiguous_copy();
  const Tensor grey = expected(kSrvgg, concat({a, a, a}, 0));
  const Tensor luma = slice(grey, 0, 0, 1) * 0.299 + slice(grey, 0, 1, 2) * 0.587 + slice(grey, 0, 2, 3) * 0.114;
  EXPECT_LE(max_diff(slice(out, 0, 3, 4), luma, true), 1.0 / 65535 + 1e-6);
  EXPECT_LE(max_diff(slice(out, 0, 0, 3), expected(kSrvgg, slice(stored, 0, 0, 3).contiguous_copy()), true),
            1.0 / 65535 + 1e-6);
}

TEST_F(MapsUpscaleCliTest, OddSizesAndChains) {
  io::write_image(dir_ / "odd.exr", image(3, 9, 7), {.format = io::PixelFormat::float32});
  ASSERT_EQ(upscale("--weights " + kRrdbX2.string() + " --in odd.exr --out odd2.exr").code, 0);
  EXPECT_EQ(io::read_image(dir_ / "odd2.exr").shape(), (Shape{3, 18, 14}));
  const test::CliResult r = upscale("--weights " + kRrdbX2.string() + " --weights " + kSrvgg.string() +
                                    " --in odd.exr --out chain.exr --tile 0");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(io::read_image(dir_ / "chain.exr").shape(), (Shape{3, 72, 56}));
}

TEST_F(MapsUpscaleCliTest, BadInputsExit1AndWriteNothing) {
  io::write_image(dir_ / "grey.png", image(1, 8, 8));
  test::CliResult r = upscale("--weights " + kSrvgg.string() + " --in grey.png --out x.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "headforge: error:");
  EXPECT_HAS(r.err, "1 colour channel");
  EXPECT_HAS(r.err, "takes 3");
  r = upscale("--weights " + kSrvgg.string() + " --in missing.png --out x.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "missing.png");
  r = upscale("--weights nothing.h5 --in grey.png --out x.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "nothing.h5");
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  EXPECT_EQ(upscale("--weights " + kSrvgg.string() + " --in grey.png --out x.png --tile -1").code, 2);
  EXPECT_EQ(upscale("--in grey.png --out x.png").code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

}  // namespace
}  // namespace hf
