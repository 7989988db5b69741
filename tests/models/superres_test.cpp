// Super-resolution networks and tiled inference (issue 13; spec §7.4): pixel-unshuffle inverts pixel-shuffle; the
// output is scale x the input for x1, x2 and x4 (RRDBNet) and SRVGGNetCompact; tiles with a padding that covers
// the receptive field agree with the untiled output to 1e-5, also across thread counts; bad inputs and bad
// checkpoints are errors naming what was expected.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "framework/autograd/grad_mode.h"
#include "framework/core/threads.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/ops/arith.h"
#include "framework/ops/resample.h"
#include "models/superres/degradation.h"
#include "models/superres/superres_model.h"
#include "models/superres/tiled_upscale.h"
#include "tests/support/fixtures.h"
#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"

namespace hf::superres {
namespace {

namespace fs = std::filesystem;

double max_abs_diff(const Tensor& a, const Tensor& b) {
  const std::vector<float> x = a.contiguous_copy().to_vector<float>(), y = b.contiguous_copy().to_vector<float>();
  EXPECT_EQ(x.size(), y.size());
  double m = 0;
  for (size_t i = 0; i < x.size(); ++i) m = std::max(m, static_cast<double>(std::abs(x[i] - y[i])));
  return m;
}

TEST(Superres, PixelUnshuffleInvertsPixelShuffle) {
  Generator gen(3);
  const Tensor x = Tensor::randn({2, 12, 3, 5}, gen);
  for (int64_t r : {2, 4})
    if (12 % (r * r) == 0) EXPECT_EQ(max_abs_diff(pixel_unshuffle(pixel_shuffle(x, r), r), x), 0.0);
  const Tensor y = Tensor::randn({1, 3, 8, 12}, gen);
  EXPECT_EQ(max_abs_diff(pixel_shuffle(pixel_unshuffle(y, 4), 4), y), 0.0);
}

TEST(Superres, OutputIsScaleTimesInput) {
  NoGradGuard ng;
  Generator gen(4);
  for (int64_t s : {1, 2, 4}) {
    Rrdbnet g(3, 3, {.scale = s, .num_feat = 4, .num_block = 1, .num_grow_ch = 2}, gen);
    const Tensor y = g.forward(Tensor::rand({2, 3, 16, 12}, gen));
    EXPECT_EQ(y.shape(), (Shape{2, 3, 16 * s, 12 * s})) << "scale " << s;
    EXPECT_EQ(g.size_multiple(), 4 / s);
  }
  SrvggNetCompact c(1, 1, {.scale = 4, .num_feat = 4, .num_conv = 1}, gen);
  EXPECT_EQ(c.forward(Tensor::rand({1, 1, 16, 16}, gen)).shape(), (Shape{1, 1, 64, 64}));
}

// RRDBNet with one block has a receptive radius of 18 input pixels (15 dense convs, conv_first, conv_body, and
// about one more through the upsampling convs), SRVGG with 3 convs 6: a padding of 20 covers both.
TEST(Superres, TiledEqualsUntiledWhenThePadCoversTheReceptiveField) {
  Generator gen(5);
  Rrdbnet rrdb(3, 3, {.scale = 4, .num_feat = 8, .num_block = 1, .num_grow_ch = 4}, gen);
  SrvggNetCompact srvgg(3, 3, {.scale = 4, .num_feat = 8, .num_conv = 2}, gen);
  const Tensor x = Tensor::rand({1, 3, 64, 56}, gen);
  for (pix2pix::ImageTranslator* g : std::initializer_list<pix2pix::ImageTranslator*>{&rrdb, &srvgg}) {
    g->eval();
    const Tensor whole = tiled_upscale(*g, x, {.tile = 0, .pad = 0});
    EXPECT_EQ(whole.shape(), (Shape{1, 3, 256, 224}));
    const Tensor tiled = tiled_upscale(*g, x, {.tile = 16, .pad = 20});
    EXPECT_LT(max_abs_diff(tiled, whole), 1e-5);
    // Real-ESRGAN's default pad (10) on RRDBNet leaves seams: reported, not zero.
    const Tensor thin = tiled_upscale(*g, x, {.tile = 16, .pad = 2});
    EXPECT_GT(max_abs_diff(thin, whole), 1e-5) << "a pad of 2 should not reach the untiled result";
  }
  std::vector<float> one, four;
  const int saved = num_threads();
  set_num_threads(1);
  one = tiled_upscale(rrdb, x, {.tile = 16, .pad = 10}).to_vector<float>();
  set_num_threads(4);
  four = tiled_upscale(rrdb, x, {.tile = 16, .pad = 10}).to_vector<float>();
  set_num_threads(saved);
  EXPECT_EQ(one, four);
}

// Wraps a network and notes whether any forward left a graph behind (its output requiring grad).
class GraphProbe : public pix2pix::ImageTranslator {
 public:
  explicit GraphProbe(std::shared_ptr<pix2pix::ImageTranslator> g) : g_(register_module("g", std::move(g))) {}
  Tensor forward(const Tensor& x, Generator* noise) const override {
    Tensor y = g_->forward(x, noise);
    if (y.requires_grad()) recorded = true;
    ++tiles;
    return y;
  }
  int64_t in_channels() const override { return g_->in_channels(); }
  int64_t out_channels() const override { return g_->out_channels(); }
  int64_t size_multiple() const override { return g_->size_multiple(); }
  int64_t scale() const override { return g_->scale(); }
  mutable std::atomic<bool> recorded{false};
  mutable std::atomic<int64_t> tiles{0};

 private:
  std::shared_ptr<pix2pix::ImageTranslator> g_;
};

// Inference records no tape (the parameters require grad, yet no tile's output does): the memory beyond the output
// is a tile's activations a thread, not the whole image's graph. max_tiles runs only that many tiles.
TEST(Superres, TilesRunWithoutAGraph) {
  Generator gen(9);
  auto rrdb = std::make_shared<Rrdbnet>(3, 3, RrdbnetOptions{.scale = 4, .num_feat = 4, .num_block = 1,
                                                              .num_grow_ch = 2}, gen);
  GraphProbe probe(rrdb);
  probe.eval();
  const Tensor x = Tensor::rand({1, 3, 12, 12}, gen);
  probe.forward(x, nullptr);
  ASSERT_TRUE(probe.recorded) << "the probe must see a graph when one is recorded";
  probe.recorded = false;
  probe.tiles = 0;
  tiled_upscale(probe, x, {.tile = 4, .pad = 2});
  EXPECT_FALSE(probe.recorded);
  EXPECT_EQ(probe.tiles, 9);
  probe.tiles = 0;
  const Tensor part = tiled_upscale(probe, x, {.tile = 4, .pad = 2, .max_tiles = 2});
  EXPECT_EQ(probe.tiles, 2);
  EXPECT_EQ(part.shape(), (Shape{1, 3, 48, 48}));
}

TEST(Superres, TileProgressCountsEveryTile) {
  Generator gen(6);
  SrvggNetCompact g(1, 1, {.scale = 2, .num_feat = 4, .num_conv = 1}, gen);
  g.eval();
  int64_t last = 0, total = 0;
  tiled_upscale(g, Tensor::rand({1, 1, 20, 30}, gen), {.tile = 10, .pad = 3}, [&](int64_t d, int64_t t) {
    last = d;
    total = t;
  });
  EXPECT_EQ(total, 6);
  EXPECT_EQ(last, 6);
}

TEST(Superres, DegradeShrinksByTheScale) {
  Generator gen(7);
  const Tensor hi = Tensor::rand({2, 1, 32, 32}, gen);
  EXPECT_EQ(degrade(hi, 4).shape(), (Shape{2, 1, 8, 8}));
  EXPECT_EQ(degrade(hi, 2, 1.0).shape(), (Shape{2, 1, 16, 16}));
  test::expect_values(to_dtype(degrade(Tensor::full({1, 1, 16, 16}, 0.25), 4, 0.8), DType::f64),
                      std::vector<double>(16, 0.25), 1e-6);
  test::expect_error([&] { degrade(Tensor::rand({1, 1, 10, 10}, gen), 4); }, "multiples of the scale 4");
}

TEST(Superres, BadInputs) {
  Generator gen(8);
  Rrdbnet x2(3, 3, {.scale = 2, .num_feat = 4, .num_block = 1, .num_grow_ch = 2}, gen);
  x2.eval();
  test::expect_error([&] { x2.forward(Tensor::rand({1, 1, 8, 8}, gen)); }, "RRDBNet");
  test::expect_error([&] { x2.forward(Tensor::rand({1, 3, 7, 8}, gen)); }, {"RRDBNet", "multiples of 2"});
  test::expect_error([&] { tiled_upscale(x2, Tensor::rand({1, 3, 9, 8}, gen), {}); }, "multiples of 2");
  test::expect_error([&] { tiled_upscale(x2, Tensor::rand({1, 1, 8, 8}, gen), {}); }, "[N, 3, H, W]");
  test::expect_error([&] { Rrdbnet(3, 3, {.scale = 3}, gen); }, "scale must be 1, 2 or 4");
  test::expect_error([&] { SrvggNetCompact(3, 3, {.act_type = "gelu"}, gen); }, "act_type");
  UnetDiscriminatorSN d(3, {.num_feat = 2}, gen);
  test::expect_error([&] { d.forward(Tensor::rand({1, 3, 12, 12}, gen)); }, "multiples of 8");
}

class SuperresCheckpoint : public test::TempDirTest {};

TEST_F(SuperresCheckpoint, BadFilesAreErrorsNamingThem) {
  test::expect_error([&] { load_superres(dir_ / "missing.h5"); }, "missing.h5");
  {
    std::ofstream(dir_ / "garbage.h5") << "not hdf5";
  }
  test::expect_error([&] { load_superres(dir_ / "garbage.h5"); }, "garbage.h5");
  // Truncated: the first half of a converted file.
  const fs::path good = test::fixtures_dir() / "superres" / "converted_srvgg_x4.h5";
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir_ / "truncated.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  test::expect_error([&] { load_superres(dir_ / "truncated.h5"); }, "truncated.h5");
  // Another model type.
  io::Checkpoint ck = io::load_checkpoint(good);
  ck.model_type = "unet";
  io::save_checkpoint(dir_ / "unet.h5", ck);
  test::expect_error([&] { load_superres(dir_ / "unet.h5"); }, {"unet.h5", "'rrdbnet' or 'srvgg'"});
  // A weight of the wrong shape, and a missing record.
  ck = io::load_checkpoint(good);
  for (auto& [n, t] : ck.model.parameters)
    if (n == "G.body.0.weight") t = Tensor::zeros({8, 3, 5, 5});
  io::save_checkpoint(dir_ / "shape.h5", ck);
  test::expect_error([&] { load_superres(dir_ / "shape.h5"); }, {"shape.h5", "body.0.weight"});
  ck = io::load_checkpoint(good);
  std::erase_if(ck.model.buffers, [](const auto& b) { return b.first == "arch.G.num_conv"; });
  io::save_checkpoint(dir_ / "norecord.h5", ck);
  test::expect_error([&] { load_superres(dir_ / "norecord.h5"); }, {"norecord.h5", "arch.G.num_conv"});
}

}  // namespace
}  // namespace hf::superres
