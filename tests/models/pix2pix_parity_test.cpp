// PyTorch parity of the pix2pix U-Net (batch norm, depth 5; instance norm, depth 5) and SPADE's multi-scale
// spectral-instance discriminator (num_D 2, n_layers 4), against fixtures from scripts/make_torch_fixtures.py (the
// reference modules written out as in pix2pix's networks.py and SPADE's discriminator.py): the state dict loads by
// name, then forward, the gradients of sum_i <out_i, g_i> in x and every parameter, and the buffers after the
// forward (batch-norm running statistics, spectral norm's u and v), all in training mode, float32 and float64.
#include <gtest/gtest.h>

#include "models/pix2pix/patch_discriminator.h"
#include "models/pix2pix/unet.h"
#include "tests/support/fixtures.h"
#include "tests/support/module_parity.h"

namespace hf::pix2pix {
namespace {

using test::expect_module_parity;

void unet_case(const char* fixture, int64_t in, int64_t out, UnetOptions opt) {
  const test::Fixture fx = test::Fixture::named(fixture);
  test::for_each_float_dtype([&](DType dtype) {
    Generator gen(1);
    UnetGenerator g(in, out, opt, gen, dtype);
    expect_module_parity(g, fx, dtype, [&](const Tensor& x) { return std::vector<Tensor>{g.forward(x, &gen)}; });
  });
}

TEST(Pix2pixParity, UnetBatchNormDepth5) {
  unet_case("unet_batch_depth5", 3, 2, {.depth = 5, .ngf = 2, .norm = "batch", .dropout = false});
}

TEST(Pix2pixParity, UnetInstanceNormDepth5) {
  unet_case("unet_instance_depth5", 4, 3, {.depth = 5, .ngf = 2, .norm = "instance", .dropout = false});
}

TEST(Pix2pixParity, MultiscaleSpectralInstanceDiscriminator) {
  const test::Fixture fx = test::Fixture::named("multiscale_discriminator");
  test::for_each_float_dtype([&](DType dtype) {
    Generator gen(1);
    MultiscaleDiscriminator d(5, {.num_D = 2, .n_layers = 4, .ndf = 2, .norm = "spectralinstance"}, gen, dtype);
    expect_module_parity(d, fx, dtype, [&](const Tensor& x) {
      std::vector<Tensor> flat;
      for (const auto& scale : d.forward(x))
        for (const Tensor& f : scale) flat.push_back(f);
      return flat;
    });
  });
}

}  // namespace
}  // namespace hf::pix2pix
