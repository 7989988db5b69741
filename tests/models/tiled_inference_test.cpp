// Tiled inference with cross-fading (models/pix2pix/tiled_inference.h; spec §6.2): tile origins; a pointwise network
// gives the untiled result everywhere; a network of receptive radius 2 (two 3x3 convs) gives it away from the seams
// (pixels every covering tile holds at least 2 pixels inside its shared edges) and differs on them; a U-Net (G_En)
// run in tiles gives a seamless map of the right shape.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "framework/autograd/grad_mode.h"
#include "framework/ops/conv.h"
#include "models/pix2pix/tiled_inference.h"
#include "models/pix2pix/unet.h"
#include "tests/support/op_check.h"

namespace hf::pix2pix {
namespace {

TEST(TiledInference, TileStarts) {
  EXPECT_EQ(tile_starts(40, 16, 8), (std::vector<int64_t>{0, 8, 16, 24}));
  EXPECT_EQ(tile_starts(37, 16, 4), (std::vector<int64_t>{0, 12, 21}));
  EXPECT_EQ(tile_starts(16, 16, 4), (std::vector<int64_t>{0}));
  test::expect_error([] { tile_starts(40, 16, 16); }, "0 <= overlap < tile");
}

TEST(TiledInference, PointwiseNetworkEqualsUntiledEverywhere) {
  Generator gen(1);
  const Tensor x = Tensor::randn({2, 3, 40, 37}, gen), w = Tensor::randn({2, 3, 1, 1}, gen);
  auto f = [&](const Tensor& t) { return conv2d(t, w); };
  NoGradGuard ng;
  const auto want = f(x).to_double_vector(), got = tiled_apply(x, 16, 6, f).to_double_vector();
  test::expect_near(got, want, 1e-5);
}

TEST(TiledInference, LocalNetworkEqualsUntiledAwayFromSeams) {
  Generator gen(2);
  const int64_t H = 40, W = 37, tile = 16, overlap = 8, radius = 2;
  const Tensor x = Tensor::randn({1, 2, H, W}, gen);
  const Tensor w1 = Tensor::randn({3, 2, 3, 3}, gen), w2 = Tensor::randn({1, 3, 3, 3}, gen);
  auto f = [&](const Tensor& t) { return conv2d(conv2d(t, w1, Tensor(), conv_geometry(1, 1)), w2, Tensor(),
                                                 conv_geometry(1, 1)); };
  NoGradGuard ng;
  const auto want = f(x).to_double_vector(), got = tiled_apply(x, tile, overlap, f).to_double_vector();
  // A pixel is clean along an axis when every tile covering it holds it >= radius inside each edge shared with a
  // neighbour (image borders are the network's own zero padding in both runs).
  auto clean = [&](int64_t p, int64_t size) {
    const std::vector<int64_t> s = tile_starts(size, tile, overlap);
    for (int64_t o : s) {
      if (p < o || p >= o + tile) continue;
      if (o > 0 && p - o < radius) return false;
      if (o + tile < size && o + tile - 1 - p < radius) return false;
    }
    return true;
  };
  int64_t checked = 0, seam_diffs = 0;
  for (int64_t i = 0; i < H; ++i)
    for (int64_t j = 0; j < W; ++j) {
      const size_t k = static_cast<size_t>(i * W + j);
      if (clean(i, H) && clean(j, W)) {
        ASSERT_NEAR(got[k], want[k], 1e-4 * (1 + std::abs(want[k]))) << "pixel " << i << ", " << j;
        ++checked;
      } else {
        seam_diffs += std::abs(got[k] - want[k]) > 1e-3;
      }
    }
  EXPECT_GT(checked, H * W / 3);
  EXPECT_GT(seam_diffs, 0);  // the check above would see a broken blend
}

TEST(TiledInference, UnetInTilesGivesTheWholeMap) {
  Generator gen(3);
  UnetGenerator g(3, 1, {.depth = 4, .ngf = 4, .norm = "batch"}, gen);
  g.eval();
  const Tensor x = Tensor::randn({1, 3, 48, 48}, gen);
  auto f = [&](const Tensor& t) { return g.forward(t, nullptr); };
  NoGradGuard ng;
  const Tensor whole = tiled_apply(x, 48, 8, f);
  EXPECT_EQ(whole.to_double_vector(), f(x).to_double_vector());  // one tile: the plain forward
  const Tensor tiled = tiled_apply(x, 32, 16, f);
  EXPECT_EQ(tiled.shape(), (Shape{1, 1, 48, 48}));
  for (double v : tiled.to_double_vector()) ASSERT_TRUE(v > -1 && v < 1);
}

}  // namespace
}  // namespace hf::pix2pix
