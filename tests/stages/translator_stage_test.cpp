// The translator stages (issue 12; spec §4-6) on a tiny prepared dataset (6 subjects, 32² maps, alphas {0.5, 2}):
// configs load; a few steps of every stage run and write the checkpoint layout (children G and D, optimisers G and
// D); resumption is bit-exact; StepLR at the boundary epochs; the alpha plane changes G_A's output; a dataset without
// /alphas is an error saying so; a loaded translator is deterministic in eval mode and matches the trained one.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "datasets/dataset/map_data.h"
#include "datasets/prepare/prepare.h"
#include "datasets/skin/colour.h"
#include "eval/translator_figures.h"
#include "experiments/stages/stages.h"
#include "experiments/stages/translator_schema.h"
#include "experiments/stages/translator_train.h"
#include "framework/autograd/engine.h"
#include "framework/autograd/grad_mode.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/config/training.h"
#include "framework/ops/ops.h"
#include "models/pix2pix/translator_model.h"
#include "tests/support/op_check.h"
#include "tests/support/resume_check.h"
#include "tests/support/source_root.h"
#include "tests/support/temp_dir.h"
#include "tests/support/tiny_scan_set.h"
#include "tests/support/trainer_options.h"

namespace hf::stages {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = hf::test::source_root();

// One tiny dataset with every map (and one without the alpha family) for the whole suite.
class TranslatorStageTest : public test::TempDirTest {
 protected:
  static void SetUpTestSuite() {
    shared_ = fs::temp_directory_path() / ("hf-translator-data-" + std::to_string(::getpid()));
    fs::remove_all(shared_);
    for (bool alpha : {true, false}) {
      test::TinyScanSetOptions so;
      so.with_M = so.with_displacement = true;
      so.with_alpha = alpha;
      const fs::path scans = shared_ / (alpha ? "scans" : "scans_no_alpha");
      test::write_tiny_scan_set(scans, so);
      data::PrepareOptions po;
      po.resolutions = {32};
      data::prepare_dataset(scans, shared_ / (alpha ? "data.h5" : "no_alpha.h5"), po);
    }
  }
  static void TearDownTestSuite() { fs::remove_all(shared_); }
  void SetUp() override {
    TempDirTest::SetUp();
    register_all();
  }

  // The small config shrunk: 32² maps, depth 4, ngf 4, D 2 x 2 layers of ndf 4, batch 2.
  Config config(const std::string& stage, std::vector<std::string> extra = {}, const char* data = "data.h5") const {
    std::vector<std::string> o{"data=" + (shared_ / data).string(), "res=32", "model.depth=4", "model.ngf=4",
                               "discriminator.n_layers=2", "discriminator.ndf=4", "train.epochs=0",
                               "train.steps=2", "train.checkpoint_every=0"};
    if (stage == "displacement") o.push_back("patch=16");
    o.insert(o.end(), extra.begin(), extra.end());
    return load_training_config(kRoot / "configs/small" / (stage + ".yaml"), o);
  }

  train::TrainerOptions options(const Config& cfg, const std::string& out) const {
    return test::trainer_options(cfg, cfg.type_of(""), dir_ / out);
  }

  std::unique_ptr<TranslatorTrainer> trainer(const std::string& stage, const Config& cfg, const std::string& out) {
    return TranslatorTrainer::create(stage, cfg, options(cfg, out));
  }

  static std::string params_sha(const fs::path& ckpt) {
    return io::tensors_sha256(io::load_checkpoint(ckpt).model.parameters);
  }

  static fs::path shared_;
};

fs::path TranslatorStageTest::shared_;

TEST_F(TranslatorStageTest, ConfigsLoad) {
  for (const std::string& s : translator_stages()) {
    SCOPED_TRACE(s);
    const Config small = load_training_config(kRoot / "configs/small" / (s + ".yaml"));
    EXPECT_EQ(small.type_of(""), s);
    EXPECT_EQ(small.type_of("model"), "unet");
    EXPECT_EQ(small.get_int("res"), 64);
    EXPECT_EQ(small.get_int("train.epochs"), 10);
    const Config paper = load_training_config(kRoot / "configs/paper" / (s + ".yaml"));
    EXPECT_EQ(paper.get_int("model.depth"), 8);
    EXPECT_EQ(paper.get_int("model.ngf"), 64);
    EXPECT_EQ(paper.get_int("discriminator.n_layers"), 4);
    EXPECT_EQ(paper.get_int("train.epochs"), 300);
    EXPECT_EQ(paper.get_int("train.batch"), 2);
    EXPECT_DOUBLE_EQ(paper.get_double("optim.lr"), 1e-4);
    EXPECT_EQ(paper.get_int("schedule.step_epochs"), 60);
  }
  EXPECT_EQ(load_training_config(kRoot / "configs/paper/skin_tone.yaml").get_int("res"), 256);
  EXPECT_EQ(load_training_config(kRoot / "configs/paper/reflectance.yaml").get_int("res"), 512);
}

TEST_F(TranslatorStageTest, EveryStageRunsAFewStepsAndWritesTheLayout) {
  const std::vector<std::pair<std::string, std::pair<int64_t, int64_t>>> channels{
      {"skin_tone", {4, 3}}, {"reflectance", {4, 3}}, {"specular", {3, 1}}, {"displacement", {3, 1}}};
  for (const auto& [stage, ch] : channels) {
    SCOPED_TRACE(stage);
    const Config cfg = config(stage);
    auto t = trainer(stage, cfg, stage);
    EXPECT_EQ(t->run(), train::RunOutcome::finished);
    const io::Checkpoint ck = io::load_checkpoint(t->run_dir().checkpoint(2));
    EXPECT_EQ(ck.model_type, "unet");
    bool g = false, d = false, other = false;
    for (const auto& [n, p] : ck.model.parameters) {
      g |= n.rfind("G.", 0) == 0;
      d |= n.rfind("D.", 0) == 0;
      other |= n.rfind("G.", 0) != 0 && n.rfind("D.", 0) != 0;
    }
    EXPECT_TRUE(g && d && !other);
    std::vector<std::string> opts;
    for (const auto& [n, s] : ck.optimizers) opts.push_back(n);
    EXPECT_EQ(opts, (std::vector<std::string>{"G", "D"}));
    const pix2pix::LoadedTranslator lt = pix2pix::load_translator(t->run_dir().checkpoint(2));
    EXPECT_EQ(lt.model->task().stage, stage);
    EXPECT_EQ(lt.model->task().in_channels, ch.first);
    EXPECT_EQ(lt.model->task().out_channels, ch.second);
    if (stage == "displacement") {
      EXPECT_EQ(lt.model->task().patch, 16);
      EXPECT_GT(lt.model->task().texel_cm, 0.0);
    }
  }
}

TEST_F(TranslatorStageTest, ResumeIsBitExact) {
  // Batch 2 over 5 x 2 skin-tone examples: 5 steps an epoch; the resume point (step 2) is mid-epoch, dropout on.
  test::expect_resume_is_bit_exact(
      [&](const Config& c, const std::string& name, const std::string& resume) {
        auto o = options(c, name);
        o.resume = resume;
        auto t = TranslatorTrainer::create("skin_tone", c, o);
        EXPECT_EQ(t->run(), train::RunOutcome::finished);
        return t->run_dir().checkpoint(c.get_int("train.steps"));
      },
      config("skin_tone", {"train.steps=4"}), config("skin_tone", {"train.steps=2"}));
  // The same for G_En's random crops.
  const Config d2 = config("displacement", {"train.steps=2"}), d1 = config("displacement", {"train.steps=1"});
  auto ds = trainer("displacement", d2, "d_straight");
  ds->run();
  trainer("displacement", d1, "d_resumed")->run();
  auto od = options(d2, "d_resumed");
  od.resume = "auto";
  TranslatorTrainer::create("displacement", d2, od)->run();
  EXPECT_EQ(params_sha(dir_ / "d_resumed/checkpoints/ckpt-2.h5"), params_sha(ds->run_dir().checkpoint(2)));
}

TEST_F(TranslatorStageTest, StepLRAtTheBoundaryEpochs) {
  const Config cfg = config("specular", {"optim.lr=1e-4", "schedule.step_epochs=60", "schedule.gamma=0.1"});
  auto t = trainer("specular", cfg, "lr");
  const int64_t e = t->steps_per_epoch();
  EXPECT_EQ(e, 3);  // 5 training subjects, batch 2
  EXPECT_DOUBLE_EQ(t->learning_rate_at(0), 1e-4);
  EXPECT_DOUBLE_EQ(t->learning_rate_at(59 * e), 1e-4);
  EXPECT_DOUBLE_EQ(t->learning_rate_at(60 * e - 1), 1e-4);
  EXPECT_NEAR(t->learning_rate_at(60 * e), 1e-5, 1e-18);
  EXPECT_NEAR(t->learning_rate_at(119 * e), 1e-5, 1e-18);
  EXPECT_NEAR(t->learning_rate_at(120 * e), 1e-6, 1e-18);
}

TEST_F(TranslatorStageTest, AlphaPlaneChangesTheOutput) {
  auto t = trainer("skin_tone", config("skin_tone"), "alpha");
  t->run();
  pix2pix::TranslatorModel& m = t->translator();
  m.eval();
  const TranslatorData& d = t->data();
  Generator crops(1);
  const Tensor x = d.batch({0}, crops).input;  // subject 0 at the first alpha
  const Tensor M = slice(x, 1, 0, 3);
  auto with_alpha = [&](double a) {
    NoGradGuard ng;
    return m.G().forward(concat({M, alpha_planes({a}, 0.25, 3.0, 32, 32)}, 1), nullptr);
  };
  const Tensor lo = with_alpha(0.5), hi = with_alpha(2.0);
  EXPECT_GT(max(abs(hi - lo)).item(), 1e-4);
  // dA/dalpha != 0: the gradient of the output's sum in the alpha plane.
  const Tensor plane = alpha_planes({1.0}, 0.25, 3.0, 32, 32).set_requires_grad(true);
  const Tensor y = m.G().forward(concat({M, plane}, 1), nullptr);
  const Tensor g = grad({sum(y)}, {plane})[0];
  EXPECT_GT(sum(abs(g)).item(), 1e-6);
}

TEST_F(TranslatorStageTest, DatasetWithoutAlphasSaysSo) {
  test::expect_error([&] { trainer("skin_tone", config("skin_tone", {}, "no_alpha.h5"), "x"); },
                     {"skin_tone", "no_alpha.h5", "no /alphas", "C_alpha"});
  test::expect_error([&] { trainer("skin_tone", config("skin_tone", {"alpha.held_out=[1.5]"}), "x"); },
                     {"alpha.held_out value 1.5", "/alphas"});
  test::expect_error([&] { trainer("specular", config("specular", {"res=64"}), "x"); },
                     {"resolution 64", "it has 32"});
  // The other stages do not need the alpha family.
  EXPECT_NO_THROW(trainer("reflectance", config("reflectance", {}, "no_alpha.h5"), "y"));
}

TEST_F(TranslatorStageTest, LoadedTranslatorIsDeterministicAndMatchesTheTrainedOne) {
  auto t = trainer("reflectance", config("reflectance"), "det");
  t->run();
  const pix2pix::LoadedTranslator lt = pix2pix::load_translator(t->run_dir().checkpoint(2));
  Generator crops(1);
  const Tensor xn = t->data().batch({0, 1}, crops).input;
  const Tensor x = xn * 0.5 + 0.5;  // back to map values ([0, 1] maps)
  const auto a = lt.model->translate(x).to_double_vector();
  const auto b = lt.model->translate(x).to_double_vector();
  EXPECT_EQ(a, b);
  t->translator().eval();
  EXPECT_EQ(t->translator().translate(x).to_double_vector(), a);
  for (double v : a) ASSERT_TRUE(v >= 0 && v <= 1);  // C decoded from tanh's range
}

// The paper's G_C runs at 2x G's resolution: maps smaller than the trained one are upsampled bilinearly to it
// before the network (issue 12), larger ones are run as they are.
TEST_F(TranslatorStageTest, SmallerInputsAreUpsampledToTheTrainedResolution) {
  auto t = trainer("reflectance", config("reflectance"), "upsample");
  t->run();
  const pix2pix::LoadedTranslator lt = pix2pix::load_translator(t->run_dir().checkpoint(2));
  const pix2pix::TranslatorModel& gc = *lt.model;
  ASSERT_EQ(gc.task().res, 32);
  Generator crops(1);
  const Tensor x32 = t->data().batch({0}, crops).input * 0.5 + 0.5;  // [1, 4, 32, 32] map values
  const Tensor x16 = resize_bilinear(x32, 16, 16);
  const Tensor y16 = gc.translate(x16);
  EXPECT_EQ(y16.shape(), (Shape{1, 3, 32, 32}));
  EXPECT_EQ(y16.to_double_vector(), gc.translate(resize_bilinear(x16, 32, 32)).to_double_vector());
  EXPECT_EQ(gc.at_trained_resolution(resize_bilinear(x32, 16, 8)).shape(), (Shape{1, 4, 32, 16}));
  // At or above the trained resolution nothing is resampled.
  EXPECT_EQ(gc.at_trained_resolution(x32).to_double_vector(), x32.to_double_vector());
  EXPECT_EQ(gc.translate(resize_bilinear(x32, 64, 64)).shape(), (Shape{1, 3, 64, 64}));
}

// eval skin-tone's figures on a briefly trained G_A: the tone sweep's points span /alphas, its verdict follows its
// own points, the truth is the dataset's mean L*; the error marks the held-out alpha (issue 12).
TEST_F(TranslatorStageTest, SkinToneFiguresFollowTheirPoints) {
  auto t = trainer("skin_tone", config("skin_tone"), "figs");
  t->run();
  const pix2pix::LoadedTranslator ga = pix2pix::load_translator(t->run_dir().checkpoint(2));
  const data::MapData d = data::read_map_data(shared_ / "data.h5", 32, {"M", "A_alpha"});
  const std::vector<int64_t> subjects{0, 1};
  const eval::ToneSweep sw = eval::tone_sweep(*ga.model, d, subjects, 6);
  ASSERT_EQ(sw.points.size(), 7u);
  EXPECT_DOUBLE_EQ(sw.points.front().alpha, 0.5);
  EXPECT_DOUBLE_EQ(sw.points.back().alpha, 2.0);
  int64_t reversals = 0;
  const double overall = sw.points.back().lightness - sw.points.front().lightness;
  double largest = 0;
  for (size_t i = 1; i < sw.points.size(); ++i) {
    const double step = sw.points[i].lightness - sw.points[i - 1].lightness;
    reversals += step * overall < 0;
    largest = std::max(largest, std::abs(step));
  }
  EXPECT_EQ(sw.reversals, reversals);
  EXPECT_EQ(sw.monotone, reversals == 0);
  EXPECT_DOUBLE_EQ(sw.largest_step, largest);
  ASSERT_EQ(sw.truth.size(), 2u);
  const Tensor& skin = d.masks.at("skin");
  for (size_t k = 0; k < 2; ++k) {
    double want = 0;
    for (int64_t s : subjects)
      want += data::mean_lab_of_map(select(select(d.map("A_alpha"), 0, s), 0, static_cast<int64_t>(k)), skin)[0] / 2;
    EXPECT_NEAR(sw.truth[k].lightness, want, 1e-9);
  }
  // More alpha gives a darker truth here (the tiny set's C_alpha family darkens with alpha).
  EXPECT_LT(sw.truth[1].lightness, sw.truth[0].lightness);
  const eval::SkinToneError e = eval::skin_tone_error(*ga.model, d, subjects, {2.0});
  ASSERT_EQ(e.alphas.size(), 2u);
  EXPECT_TRUE(e.alphas[0].trained);
  EXPECT_FALSE(e.alphas[1].trained);
  EXPECT_EQ(e.alphas[0].change_de, -1);  // no alpha 1 in {0.5, 2}
  for (const auto& a : e.alphas) EXPECT_GT(a.mean_de, 0);
  test::expect_error([&] { eval::tone_sweep(*ga.model, d, subjects, 0); }, {"steps must be at least 1"});
}

}  // namespace
}  // namespace hf::stages
