// Stage superres (issue 13; spec §7) on a tiny prepared dataset (6 subjects, every 3rd a test one, 32² maps, and
// one also prepared at 8²): configs load; a few steps (x4 from 8² to 32², the small RRDBNet) write the checkpoint
// layout (G, D only with the GAN term, /ema/parameters/G.*, optimisers G and D), resume bit-exactly, and give a
// checkpoint load_superres reads; --init takes a converted official-layout file (names and shapes checked);
// inputs come from /maps/8/ when the dataset has them; the figures run; bad configs are errors naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "datasets/prepare/prepare.h"
#include "eval/superres_metrics.h"
#include "experiments/stages/stages.h"
#include "experiments/stages/superres_train.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/config/training.h"
#include "tests/support/fixtures.h"
#include "tests/support/op_check.h"
#include "tests/support/source_root.h"
#include "tests/support/temp_dir.h"
#include "tests/support/tiny_scan_set.h"
#include "tests/support/trainer_options.h"

namespace hf::stages {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = hf::test::source_root();

class SuperresStageTest : public test::TempDirTest {
 protected:
  static void SetUpTestSuite() {
    shared_ = fs::temp_directory_path() / ("hf-superres-data-" + std::to_string(::getpid()));
    fs::remove_all(shared_);
    test::TinyScanSetOptions so;
    so.with_displacement = so.with_splits = true;
    test::write_tiny_scan_set(shared_ / "scans", so);
    data::PrepareOptions po;
    po.resolutions = {32};
    data::prepare_dataset(shared_ / "scans", shared_ / "data.h5", po);
    po.resolutions = {32, 8};
    data::prepare_dataset(shared_ / "scans", shared_ / "two_res.h5", po);
  }
  static void TearDownTestSuite() { fs::remove_all(shared_); }
  void SetUp() override {
    TempDirTest::SetUp();
    register_all();
  }

  // The small config at 32²: x4 from 8², batch 2, two steps.
  Config config(std::vector<std::string> extra = {}, const char* data = "data.h5") const {
    std::vector<std::string> o{"data=" + (shared_ / data).string(), "res=32", "train.epochs=0", "train.steps=2",
                               "train.batch=2", "train.checkpoint_every=0", "discriminator.num_feat=4"};
    o.insert(o.end(), extra.begin(), extra.end());
    return load_training_config(kRoot / "configs/small/superres.yaml", o);
  }
  std::unique_ptr<SuperresTrainer> trainer(const Config& cfg, const std::string& out,
                                           const std::string& resume = "", const fs::path& init = {}) {
    auto o = test::trainer_options(cfg, "superres", dir_ / out);
    o.resume = resume;
    o.init = init;
    return SuperresTrainer::create(cfg, o);
  }
  static std::string params_sha(const fs::path& ckpt) {
    return io::tensors_sha256(io::load_checkpoint(ckpt).model.parameters);
  }
  static std::string vgg19() { return (test::fixtures_dir() / "vgg19" / "converted.h5").string(); }
  static fs::path shared_;
};

fs::path SuperresStageTest::shared_;

TEST_F(SuperresStageTest, ConfigsLoad) {
  const Config small = load_training_config(kRoot / "configs/small/superres.yaml");
  EXPECT_EQ(small.type_of(""), "superres");
  EXPECT_EQ(small.type_of("model"), "rrdbnet");
  EXPECT_EQ(small.get_int("model.num_block"), 2);
  EXPECT_EQ(small.get_int("model.num_feat"), 16);
  EXPECT_EQ(small.get_int("model.num_grow_ch"), 8);
  EXPECT_EQ(small.get_int("res"), 64);
  EXPECT_EQ(small.get_int("scale"), 4);
  for (const char* p : {"superres_1k_colour", "superres_1k_colour_x2", "superres_1k_data", "superres_4k_colour",
                        "superres_4k_data"}) {
    SCOPED_TRACE(p);
    const Config c = load_training_config(kRoot / "configs/paper" / (std::string(p) + ".yaml"));
    EXPECT_EQ(c.get_int("model.num_block"), 23);
    EXPECT_EQ(c.get_int("model.num_feat"), 64);
    EXPECT_DOUBLE_EQ(c.get_double("optim.lr"), 1e-4);
    EXPECT_DOUBLE_EQ(c.get_double("optim.beta2"), 0.99);
    EXPECT_DOUBLE_EQ(c.get_double("loss.gan_weight"), 0.1);
    EXPECT_FALSE(c.get_list<std::string>("maps").empty());
  }
  EXPECT_EQ(load_training_config(kRoot / "configs/paper/superres_4k_data.yaml").get_int("res"), 4096);
}

TEST_F(SuperresStageTest, AFewStepsWriteTheLayoutAndResumeBitExactly) {
  for (bool gan : {false, true}) {
    SCOPED_TRACE(gan ? "GAN" : "L1 only");
    const std::string tag = gan ? "gan" : "l1";
    const std::vector<std::string> extra{gan ? "loss.gan_weight=0.1" : "loss.gan_weight=0",
                                         "degradation.noise=0.01", "maps=[C, S]", "model.num_block=1"};
    test::expect_error([&] { trainer(config(extra), "mixed"); }, {"channel count", "C", "S"});
    std::vector<std::string> ok = extra;
    ok[2] = "maps=[S, displacement]";
    ok.push_back("patch=16");
    const Config cfg = config(ok);
    auto t = trainer(cfg, tag);
    EXPECT_EQ(t->run(), train::RunOutcome::finished);
    const io::Checkpoint ck = io::load_checkpoint(t->run_dir().checkpoint(2));
    EXPECT_EQ(ck.model_type, "rrdbnet");
    bool d = false;
    for (const auto& [n, p] : ck.model.parameters) d |= n.rfind("D.", 0) == 0;
    EXPECT_EQ(d, gan);
    EXPECT_FALSE(ck.ema.parameters.empty());
    EXPECT_EQ(ck.ema.parameters.front().first.rfind("G.", 0), 0u);
    std::vector<std::string> opts;
    for (const auto& [n, s] : ck.optimizers) opts.push_back(n);
    EXPECT_EQ(opts, gan ? (std::vector<std::string>{"G", "D"}) : (std::vector<std::string>{"G"}));
    const superres::LoadedSuperres net = superres::load_superres(t->run_dir().checkpoint(2));
    EXPECT_TRUE(net.from_ema);
    EXPECT_EQ(net.task.maps, (std::vector<std::string>{"S", "displacement"}));
    EXPECT_EQ(net.task.map_scale[0], 1.0);
    EXPECT_GT(net.task.map_scale[1], 0.0);
    EXPECT_EQ(net.task.patch, 16);
    // Resume: one step, then on to two, equals two straight (crops, noise and the sampler checkpointed).
    const Config one = config([&] { auto v = ok; v.push_back("train.steps=1"); return v; }());
    trainer(one, tag + "_resumed")->run();
    EXPECT_EQ(trainer(cfg, tag + "_resumed", "auto")->run(), train::RunOutcome::finished);
    EXPECT_EQ(params_sha(dir_ / (tag + "_resumed") / "checkpoints/ckpt-2.h5"), params_sha(t->run_dir().checkpoint(2)));
  }
}

// The perceptual term with user-given VGG19 weights (the width-4 fixture): steps run, G_percep is logged.
TEST_F(SuperresStageTest, PerceptualTermRunsWithGivenVgg19Weights) {
  auto t = trainer(config({"loss.perceptual_weight=1", "loss.perceptual_vgg19=" + vgg19(), "model.num_block=1"}), "pe");
  EXPECT_EQ(t->run(), train::RunOutcome::finished);
  std::ifstream stats(t->run_dir().stats());
  const std::string text((std::istreambuf_iterator<char>(stats)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("G_percep"), std::string::npos) << text;
}

TEST_F(SuperresStageTest, InitTakesConvertedOfficialWeights) {
  const fs::path converted = test::fixtures_dir() / "superres" / "converted_rrdbnet_x4.h5";
  auto t = trainer(config(), "init", "", converted);
  EXPECT_EQ(t->run(), train::RunOutcome::finished);
  // A different architecture is refused naming the tensor.
  test::expect_error([&] { trainer(config({"model.num_feat=8"}), "init_bad", "", converted)->run(); },
                     {"converted_rrdbnet_x4.h5", "conv_first.weight"});
  test::expect_error(
      [&] { trainer(config(), "init_srvgg", "", test::fixtures_dir() / "superres" / "converted_srvgg_x4.h5")->run(); },
      "srvgg");
}

TEST_F(SuperresStageTest, InputsFromTheDatasetWhenItHasTheLowResolution) {
  const superres::SuperresPairs stored = superres::read_superres_pairs(shared_ / "two_res.h5", {"C"}, 32, 4, 0, 0);
  EXPECT_TRUE(stored.lo_from_dataset);
  EXPECT_EQ(stored.lo.shape(), (Shape{stored.subjects, 3, 8, 8}));
  const superres::SuperresPairs degraded = superres::read_superres_pairs(shared_ / "data.h5", {"C"}, 32, 4, 0, 1);
  EXPECT_FALSE(degraded.lo_from_dataset);
  EXPECT_EQ(degraded.subjects, 2);  // every 3rd of 6 is a test subject
  test::expect_error([&] { superres::read_superres_pairs(shared_ / "data.h5", {"N"}, 32, 4, 0, 0); },
                     "normals are never upscaled");
}

TEST_F(SuperresStageTest, FiguresRunOnTheTestSplit) {
  auto t = trainer(config({"model.num_block=1"}), "fig");
  t->run();
  const superres::LoadedSuperres net = superres::load_superres(t->run_dir().checkpoint(2));
  const eval::SuperresFigures f = eval::superres_figures(net, shared_ / "data.h5", 1, {.tile = 4, .pad = 10});
  ASSERT_EQ(f.maps.size(), 1u);
  EXPECT_EQ(f.maps[0].subjects, 2);
  EXPECT_GT(f.maps[0].psnr_bicubic, 10.0);
  EXPECT_TRUE(std::isfinite(f.maps[0].psnr_sr));
  EXPECT_LE(f.maps[0].ssim_sr, 1.0);
  EXPECT_GE(f.max_seam, 0.0);
}

TEST_F(SuperresStageTest, BadConfigsAreErrors) {
  test::expect_error([&] { config({"scale=3"}); }, "scale must be 2 or 4");
  test::expect_error([&] { trainer(config({"loss.perceptual_weight=1"}), "p"); },
                     {"perceptual_weight 1", "VGG19", "loss.perceptual_vgg19", "--kind vgg19"});
  test::expect_error([&] { trainer(config({"loss.perceptual_weight=1", "loss.perceptual_vgg19=none.h5"}), "p"); },
                     "none.h5");
  const std::string not_vgg = (test::fixtures_dir() / "superres" / "converted_srvgg_x4.h5").string();
  test::expect_error([&] { trainer(config({"loss.perceptual_weight=1", "loss.perceptual_vgg19=" + not_vgg}), "p"); },
                     {"converted_srvgg_x4.h5", "not VGG19"});
  test::expect_error([&] { trainer(config({"loss.perceptual_weight=1", "patch=8", "loss.perceptual_vgg19=" + vgg19()}), "p"); },
                     {"patches (8)", "at least 16"});
  test::expect_error([&] { trainer(config({"model.scale=2"}), "s"); }, {"model.scale 2", "scale 4"});
  test::expect_error([&] { trainer(config({"patch=12", "loss.gan_weight=0.1"}), "g"); }, "multiples of 8");
  test::expect_error([&] { trainer(config({"maps=[A_alpha]"}), "a"); }, "A_alpha");
}

TEST(SuperresMetrics, PsnrAndSsim) {
  const Tensor a = Tensor::full({1, 1, 16, 16}, 0.5);
  EXPECT_DOUBLE_EQ(eval::psnr(a, a, 1.0), 100.0);
  EXPECT_NEAR(eval::ssim(a, a, 1.0), 1.0, 1e-12);
  const Tensor b = Tensor::full({1, 1, 16, 16}, 0.6);
  EXPECT_NEAR(eval::psnr(a, b, 1.0), 20.0, 1e-5);  // MSE 0.01
  EXPECT_LT(eval::ssim(a, b, 1.0), 1.0);
}

}  // namespace
}  // namespace hf::stages
