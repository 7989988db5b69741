// PyTorch parity of the super-resolution networks (issue 13; spec §7), against fixtures from
// scripts/make_superres_fixtures.py (BasicSR's RRDBNet, Real-ESRGAN's SRVGGNetCompact and UNetDiscriminatorSN written
// out with their official names): state dict by name, forward, gradients in x and every parameter, spectral norm's
// u and v after a training forward, float32 and float64; and official-layout state dicts converted by
// scripts/convert_weights.py --kind real-esrgan, loaded by load_superres, against torch's output to 1e-4.
#include <gtest/gtest.h>

#include "models/superres/rrdbnet.h"
#include "models/superres/srvgg.h"
#include "models/superres/superres_model.h"
#include "models/superres/tiled_upscale.h"
#include "models/superres/unet_discriminator.h"
#include "tests/support/fixtures.h"
#include "tests/support/module_parity.h"

namespace hf::superres {
namespace {

using test::expect_module_parity;

void rrdbnet_case(const char* fixture, int64_t channels, RrdbnetOptions opt) {
  const test::Fixture fx = test::Fixture::named(std::string("superres/") + fixture);
  test::for_each_float_dtype([&](DType dtype) {
    Generator gen(1);
    Rrdbnet g(channels, channels, opt, gen, dtype);
    expect_module_parity(g, fx, dtype, [&](const Tensor& x) { return std::vector<Tensor>{g.forward(x)}; });
  });
}

TEST(SuperresParity, RrdbnetX4) { rrdbnet_case("rrdbnet_x4", 3, {.scale = 4, .num_feat = 8, .num_block = 1, .num_grow_ch = 4}); }
TEST(SuperresParity, RrdbnetX2PixelUnshuffle) {
  rrdbnet_case("rrdbnet_x2", 1, {.scale = 2, .num_feat = 6, .num_block = 1, .num_grow_ch = 4});
}
TEST(SuperresParity, RrdbnetX1PixelUnshuffle) {
  rrdbnet_case("rrdbnet_x1", 3, {.scale = 1, .num_feat = 4, .num_block = 1, .num_grow_ch = 4});
}

TEST(SuperresParity, SrvggCompactPrelu) {
  const test::Fixture fx = test::Fixture::named("superres/srvgg_x4");
  test::for_each_float_dtype([&](DType dtype) {
    Generator gen(1);
    SrvggNetCompact g(3, 3, {.scale = 4, .num_feat = 8, .num_conv = 2, .act_type = "prelu"}, gen, dtype);
    expect_module_parity(g, fx, dtype, [&](const Tensor& x) { return std::vector<Tensor>{g.forward(x)}; });
  });
}

TEST(SuperresParity, UnetDiscriminatorSpectralNorm) {
  const test::Fixture fx = test::Fixture::named("superres/unet_discriminator_sn");
  test::for_each_float_dtype([&](DType dtype) {
    Generator gen(1);
    UnetDiscriminatorSN d(3, {.num_feat = 4, .skip_connection = true}, gen, dtype);
    expect_module_parity(d, fx, dtype, [&](const Tensor& x) { return std::vector<Tensor>{d.forward(x)}; });
  });
}

// A converted official-layout file: load_superres rebuilds the architecture from its record and runs like torch.
void converted_case(const char* name, const std::string& type, int64_t scale) {
  const LoadedSuperres net = load_superres(test::fixtures_dir() / "superres" / (std::string(name) + ".h5"));
  EXPECT_EQ(net.spec.type, type);
  EXPECT_EQ(net.G->scale(), scale);
  EXPECT_TRUE(net.task.maps.empty());
  const test::Fixture fx = test::Fixture::named(std::string("superres/") + name + "_ref");
  const Tensor y = tiled_upscale(*net.G, fx.get("x"), {.tile = 0, .pad = 0});
  test::expect_close(name, y, fx.get("y"), {.rtol = 1e-4, .atol = 1e-4});
}

TEST(SuperresParity, ConvertedRealEsrganFilesMatchTorch) {
  converted_case("converted_rrdbnet_x4", kRrdbnetType, 4);  // params_ema, the small config's size
  converted_case("converted_rrdbnet_x2", kRrdbnetType, 2);  // params
  converted_case("converted_srvgg_x4", kSrvggType, 4);      // a bare state dict
}

}  // namespace
}  // namespace hf::superres
