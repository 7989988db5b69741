// Stage `uv_baseline` (issue 15; spec §8) on the hand-made grid dataset with 16x16 C maps: the configs load, a few
// steps train without NaN and write the checkpoint layout (G with six output channels, one D, G_ema, two optimisers,
// the position encoding and the template), resume is bit-exact, `generate --uv-baseline` writes heads that `render`
// draws, and generate takes exactly one of --geometry, --pipeline and --uv-baseline.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "datasets/dataset/head_dataset.h"
#include "experiments/stages/stages.h"
#include "experiments/stages/uv_baseline_train.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/config/training.h"
#include "framework/io/image/image.h"
#include "framework/io/mesh/mesh.h"
#include "framework/ops/ops.h"
#include "tests/support/cli_run.h"
#include "tests/support/grid_head.h"
#include "tests/support/op_check.h"
#include "tests/support/resume_check.h"
#include "tests/support/source_root.h"
#include "tests/support/temp_dir.h"
#include "tests/support/trainer_options.h"

namespace hf::stages {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = hf::test::source_root();
constexpr int64_t kRes = 16;

// sRGB colour that follows the gender label.
void write_colour(io::H5File& f, const std::vector<int64_t>& gender, const std::vector<int64_t>&) {
  const auto S = static_cast<int64_t>(gender.size());
  std::vector<float> C(static_cast<size_t>(S * kRes * kRes * 3));
  for (int64_t s = 0; s < S; ++s)
    for (int64_t y = 0; y < kRes; ++y)
      for (int64_t x = 0; x < kRes; ++x) {
        const size_t p = static_cast<size_t>((s * kRes + y) * kRes + x);
        C[p * 3 + 0] = static_cast<float>(0.5 + 0.2 * gender[static_cast<size_t>(s)] + 0.1 * std::sin(0.4 * x));
        C[p * 3 + 1] = static_cast<float>(0.4 + 0.01 * y);
        C[p * 3 + 2] = 0.3f;
      }
  f.write("/maps/16/C", Tensor::from_vector<float>(C, {S, kRes, kRes, 3}));
}

class UvBaselineStageTest : public test::TempDirTest {
 protected:
  static void SetUpTestSuite() {
    register_all();
    suite_dir_ = fs::temp_directory_path() / ("hf-uv-baseline-stage-" + std::to_string(::getpid()));
    fs::create_directories(suite_dir_);
    data_ = suite_dir_ / "grid.h5";
    test::write_grid_dataset(data_, 16, 8, 10, 7, 5, write_colour);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(suite_dir_, ec);
  }

  // The small config shrunk to 16^2 and tiny widths; regularisers every 2 steps so short runs apply them.
  Config config(std::vector<std::string> extra = {}) const {
    std::vector<std::string> o{"data=" + data_.string(), "res=16", "model.z_dim=4", "model.w_dim=8",
                               "model.mapping_layers=1", "model.d_mapping_layers=1", "model.channel_base=64",
                               "model.channel_max=8", "train.batch=4", "train.epochs=0", "train.steps=4",
                               "train.checkpoint_every=0", "loss.r1_interval=2", "loss.pl_interval=2",
                               "loss.r1_gamma=1"};
    o.insert(o.end(), extra.begin(), extra.end());
    return load_training_config(kRoot / "configs/small/uv_baseline.yaml", o);
  }
  train::TrainerOptions options(const Config& cfg, const std::string& out) const {
    return test::trainer_options(cfg, "uv_baseline", dir_ / out);
  }
  static std::vector<std::string> names(const NamedTensors& t) {
    std::vector<std::string> out;
    for (const auto& [n, x] : t) out.push_back(n);
    return out;
  }
  static bool has(const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  }

  static fs::path suite_dir_, data_;
};

fs::path UvBaselineStageTest::suite_dir_, UvBaselineStageTest::data_;

TEST_F(UvBaselineStageTest, ConfigsLoad) {
  const Config small = load_training_config(kRoot / "configs/small/uv_baseline.yaml");
  EXPECT_EQ(small.type_of(""), "uv_baseline");
  EXPECT_EQ(small.type_of("model"), "uv_baseline");
  EXPECT_EQ(small.get_int("res"), 64);
  const Config texture = load_training_config(kRoot / "configs/small/texture.yaml");
  // The texture stage's recipe, so the comparison is fair.
  for (const char* key : {"model.z_dim", "model.w_dim", "model.channel_base", "model.channel_max", "train.batch",
                          "train.epochs", "loss.r1_interval", "loss.pl_interval"})
    EXPECT_EQ(small.get_int(key), texture.get_int(key)) << key;
  for (const char* key : {"loss.r1_gamma", "loss.style_mixing", "ema.kimg", "optim.lr"})
    EXPECT_DOUBLE_EQ(small.get_double(key), texture.get_double(key)) << key;
  const Config paper = load_training_config(kRoot / "configs/paper/uv_baseline.yaml");
  EXPECT_EQ(paper.get_int("res"), 256);
  EXPECT_EQ(paper.get_int("train.epochs"), 1500);
  EXPECT_EQ(paper.get_int("model.channel_max"), 512);
  test::expect_error([&] { config({"model.conditioning=zg"}); }, "conditioning");
}

TEST_F(UvBaselineStageTest, TrainsAFewStepsAndWritesTheLayout) {
  const Config cfg = config();
  auto t = UvBaselineTrainer::create(cfg, options(cfg, "run"));
  EXPECT_EQ(t->data().train.size(), 8u);
  EXPECT_EQ(t->data().reals.size(1), 6);
  EXPECT_EQ(t->run(), train::RunOutcome::finished);
  const fs::path ckpt = t->run_dir().checkpoint(4);
  const io::Checkpoint ck = io::load_checkpoint(ckpt);
  EXPECT_EQ(ck.model_type, "uv_baseline");
  const auto params = names(ck.model.parameters);
  for (const auto& n : params) EXPECT_TRUE(n.rfind("G.", 0) == 0 || n.rfind("D.", 0) == 0) << n;
  EXPECT_TRUE(has(params, "G.synthesis.b16.torgb.weight"));
  EXPECT_TRUE(has(params, "D.b16.fromrgb.weight"));
  for (const auto& [n, x] : ck.model.parameters) {
    if (n == "G.synthesis.b16.torgb.weight") {
      EXPECT_EQ(x.size(0), 6);
    }
    if (n == "D.b16.fromrgb.weight") {
      EXPECT_EQ(x.size(1), 6);
    }
    EXPECT_EQ(n.find("mapping.embed"), std::string::npos) << n;  // unconditional
    for (double v : x.to_double_vector()) ASSERT_TRUE(std::isfinite(v)) << n;
  }
  const auto buffers = names(ck.model.buffers);
  for (const char* b : {"positions.mean", "positions.scale", "template.faces", "template.uvs", "template.hash",
                        "arch.resolution", "loss.pl_mean"})
    EXPECT_TRUE(has(buffers, b)) << b;
  std::vector<std::string> opts;
  for (const auto& [n, s] : ck.optimizers) opts.push_back(n);
  EXPECT_EQ(opts, (std::vector<std::string>{"G", "D"}));
  std::ifstream stats(t->run_dir().root() / "stats.jsonl");
  std::stringstream all;
  all << stats.rdbuf();
  for (const char* key : {"\"G\"", "\"D\"", "\"r1\"", "\"pl\""})
    EXPECT_NE(all.str().find(key), std::string::npos) << key << " not in " << all.str();
  EXPECT_EQ(all.str().find("nan"), std::string::npos) << all.str();
  // The loader: G_ema, the encoding fitted on the training split, the template.
  const uv_baseline::LoadedUvBaseline m = uv_baseline::load_uv_baseline(ckpt);
  EXPECT_EQ(m.resolution, 16);
  EXPECT_EQ(m.G->img_channels, 6);
  EXPECT_EQ(m.encoding.scale, t->data().encoding.scale);
  EXPECT_EQ(m.head_template.num_vertices(), 16 * 8);
  // The real position maps read back the training subjects' vertices, up to the interpolation error of a 16^2 map
  // of a piecewise-linear surface, which a finer map shrinks.
  const data::GeometryData g = data::read_geometry_data(data_);
  const Tensor want = contiguous(select(g.vertices, 0, t->data().train[0]));
  auto readback_error = [&](const Tensor& map) {
    const std::vector<float> got = uv_baseline::read_vertices(map, m.head_template.mesh, m.encoding).to_vector<float>();
    const std::vector<float> w = want.to_vector<float>();
    double mean = 0, worst = 0;
    for (size_t i = 0; i < w.size(); i += 3) {
      const double d = std::hypot(got[i] - w[i], got[i + 1] - w[i + 1], got[i + 2] - w[i + 2]);
      mean += d / static_cast<double>(w.size() / 3);
      worst = std::max(worst, d);
    }
    return std::pair<double, double>{mean, worst};
  };
  const auto at16 = readback_error(contiguous(slice(select(t->data().reals, 0, 0), 0, 3, 6)));
  const auto at64 = readback_error(contiguous(select(
      uv_baseline::position_maps(m.head_template.mesh, reshape(want, {1, want.size(0), 3}), m.encoding, 64), 0, 0)));
  EXPECT_LT(at16.first, 0.1);  // measured 0.048 mean, 0.38 worst; 64^2: 0.011, 0.072
  EXPECT_LT(at64.first, 0.5 * at16.first);
  EXPECT_LT(at64.second, 0.5 * at16.second);
}

TEST_F(UvBaselineStageTest, ResumeIsBitExact) {
  test::expect_resume_is_bit_exact(
      [&](const Config& c, const std::string& name, const std::string& resume) {
        auto o = options(c, name);
        o.resume = resume;
        auto t = UvBaselineTrainer::create(c, o);
        EXPECT_EQ(t->run(), train::RunOutcome::finished);
        return t->run_dir().checkpoint(c.get_int("train.steps"));
      },
      config({"train.steps=4"}), config({"train.steps=2"}));
}

TEST_F(UvBaselineStageTest, GenerateWritesHeadsThatRenderDraws) {
  const Config cfg = config({"train.steps=2"});
  auto t = UvBaselineTrainer::create(cfg, options(cfg, "gen"));
  t->run();
  const fs::path ckpt = t->run_dir().checkpoint(2);
  const std::string base = "generate --uv-baseline '" + ckpt.string() + "' --seed 3 --count 2 --out ";
  const auto a = test::run_headforge(base + "'" + (dir_ / "a").string() + "'", dir_);
  ASSERT_EQ(a.code, 0) << a.err;
  const auto b = test::run_headforge(base + "'" + (dir_ / "b").string() + "'", dir_);
  ASSERT_EQ(b.code, 0) << b.err;
  for (const char* head : {"0000", "0001"})
    for (const char* f : {"mesh.obj", "maps/reflectance_C.png", "head.yaml", "uv_baseline.yaml"}) {
      ASSERT_TRUE(fs::exists(dir_ / "a" / head / f)) << head << "/" << f;
      EXPECT_EQ(test::slurp(dir_ / "a" / head / f).find("nan"), std::string::npos) << f;
    }
  EXPECT_EQ(test::slurp(dir_ / "a/0000/mesh.obj"), test::slurp(dir_ / "b/0000/mesh.obj"));  // reproducible
  EXPECT_NE(test::slurp(dir_ / "a/0000/mesh.obj"), test::slurp(dir_ / "a/0001/mesh.obj"));
  const io::TriMesh mesh = io::read_mesh(dir_ / "a/0000/mesh.obj");
  io::check_same_topology(mesh, data::read_geometry_data(data_).tmpl.mesh, "generated head");
  const io::ImageInfo c = io::probe_image(dir_ / "a/0000/maps/reflectance_C.png");
  EXPECT_EQ(c.channels, 3);
  EXPECT_EQ(c.width, kRes);
  EXPECT_EQ(c.pixel_type, "uint16");
  const auto r = test::run_headforge("render '" + (dir_ / "a/0000").string() + "' --out '" +
                                         (dir_ / "front.png").string() + "'",
                                     dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(io::probe_image(dir_ / "front.png").width, 0);
  // Not a UV baseline checkpoint: exit 1 naming it.
  const auto bad = test::run_headforge("generate --uv-baseline '" + data_.string() + "' --out '" +
                                           (dir_ / "c").string() + "'",
                                       dir_);
  EXPECT_EQ(bad.code, 1) << bad.err;
}

TEST_F(UvBaselineStageTest, GenerateTakesExactlyOneModel) {
  const std::string out = " --out '" + (dir_ / "x").string() + "'";
  const auto none = test::run_headforge("generate" + out, dir_);
  EXPECT_EQ(none.code, 2) << none.err;
  EXPECT_NE(none.err.find("--uv-baseline"), std::string::npos) << none.err;
  for (const std::string two : {"--geometry g.h5 --uv-baseline u.h5", "--pipeline p --uv-baseline u.h5",
                                "--uv-baseline u.h5 --texture t.h5", "--geometry g.h5 --pipeline p"}) {
    const auto r = test::run_headforge("generate " + two + out, dir_);
    EXPECT_EQ(r.code, 2) << two << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

}  // namespace
}  // namespace hf::stages
