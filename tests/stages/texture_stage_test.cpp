// Stage `texture` (issue 11; spec §3) on a hand-made grid dataset with 16x16 M and H maps: the configs load, a 16^2
// run on 8 maps trains without NaN and writes the checkpoint layout the issue gives (G, D_M, D_H, D_MH; G_ema; four
// optimisers; the geometry model's hash; stats names; the sample grid), resume is bit-exact, conditioning none
// removes every z_g input, and bad inputs stop with messages naming them.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "experiments/stages/geometry_train.h"
#include "experiments/stages/stages.h"
#include "experiments/stages/texture_train.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/checkpoint/record_tensors.h"
#include "framework/io/config/training.h"
#include "framework/io/image/image.h"
#include "framework/ops/ops.h"
#include "models/mesh_vae/latent_file.h"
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

// 10 subjects (8 training), maps that follow the gender label: darker M and stronger H for "male".
void write_maps(io::H5File& f, const std::vector<int64_t>& gender, const std::vector<int64_t>&) {
  const auto S = static_cast<int64_t>(gender.size());
  std::vector<float> M(static_cast<size_t>(S * kRes * kRes * 3)), H(static_cast<size_t>(S * kRes * kRes));
  for (int64_t s = 0; s < S; ++s)
    for (int64_t y = 0; y < kRes; ++y)
      for (int64_t x = 0; x < kRes; ++x) {
        const size_t p = static_cast<size_t>((s * kRes + y) * kRes + x);
        const double u = static_cast<double>(x) / kRes, v = static_cast<double>(y) / kRes;
        M[p * 3 + 0] = static_cast<float>(0.3 + 0.3 * gender[static_cast<size_t>(s)] + 0.1 * std::sin(6 * u));
        M[p * 3 + 1] = static_cast<float>(0.4 + 0.2 * v);
        M[p * 3 + 2] = 0.7f;
        H[p] = static_cast<float>(0.2 + 0.2 * gender[static_cast<size_t>(s)] * ((x + y) % 2));
      }
  f.write("/maps/16/M", Tensor::from_vector<float>(M, {S, kRes, kRes, 3}));
  f.write("/maps/16/H", Tensor::from_vector<float>(H, {S, kRes, kRes, 1}));
}

class TextureStageTest : public test::TempDirTest {
 protected:
  static void SetUpTestSuite() {
    register_all();
    suite_dir_ = fs::temp_directory_path() / ("hf-texture-stage-" + std::to_string(::getpid()));
    fs::create_directories(suite_dir_);
    data_ = suite_dir_ / "grid.h5";
    test::write_grid_dataset(data_, 16, 8, 10, 7, 5, write_maps);
    // A geometry model F trained for two steps on the same grid (the smallest hierarchy).
    const Config g = load_training_config(
        kRoot / "configs/small/geometry.yaml",
        {"data=" + data_.string(), "model.cheb_k=2", "train.batch=4", "train.epochs=0", "train.steps=2",
         "train.checkpoint_every=0", "model.full_factors=[4]", "model.part_factors=[2]",
         "model.encoder_channels=[4]", "model.decoder_channels=[4]"});
    train::TrainerOptions t = test::trainer_options(g, "geometry", suite_dir_ / "geo");
    auto trainer = GeometryTrainer::create(g, t);
    trainer->run();
    geometry_ = trainer->run_dir().checkpoint(2);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(suite_dir_, ec);
  }

  // The small config shrunk to 16^2 and tiny widths; regularisers every 2 steps so short runs apply them.
  Config config(std::vector<std::string> extra = {}) const {
    std::vector<std::string> o{"data=" + data_.string(), "geometry=" + geometry_.string(), "res=16",
                               "model.z_dim=4", "model.w_dim=8", "model.mapping_layers=1",
                               "model.d_mapping_layers=1", "model.channel_base=64", "model.channel_max=8",
                               "train.batch=4", "train.epochs=0", "train.steps=4", "train.checkpoint_every=0",
                               "loss.r1_interval=2", "loss.pl_interval=2", "loss.r1_gamma=1"};
    o.insert(o.end(), extra.begin(), extra.end());
    return load_training_config(kRoot / "configs/small/texture.yaml", o);
  }

  train::TrainerOptions options(const Config& cfg, const std::string& out) const {
    return test::trainer_options(cfg, "texture", dir_ / out);
  }

  static std::vector<std::string> names(const NamedTensors& t) {
    std::vector<std::string> out;
    for (const auto& [n, x] : t) out.push_back(n);
    return out;
  }
  static bool has(const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  }

  static fs::path suite_dir_, data_, geometry_;
};

fs::path TextureStageTest::suite_dir_, TextureStageTest::data_, TextureStageTest::geometry_;

TEST_F(TextureStageTest, ConfigsLoad) {
  const Config small = load_training_config(kRoot / "configs/small/texture.yaml");
  EXPECT_EQ(small.type_of(""), "texture");
  EXPECT_EQ(small.type_of("model"), "stylegan2");
  EXPECT_EQ(small.get_int("res"), 64);
  EXPECT_GT(small.get_int("train.epochs"), 0);
  const Config paper = load_training_config(kRoot / "configs/paper/texture.yaml");
  EXPECT_EQ(paper.get_int("res"), 256);
  EXPECT_EQ(paper.get_int("train.epochs"), 1500);
  EXPECT_EQ(paper.get_int("train.batch"), 8);
  EXPECT_DOUBLE_EQ(paper.get_double("optim.lr"), 0.002);
  EXPECT_EQ(paper.get_int("model.channel_max"), 512);
}

TEST_F(TextureStageTest, OverfitsEightMapsWithoutNaNAndWritesTheLayout) {
  const Config cfg = config({"train.steps=12"});
  auto t = TextureTrainer::create(cfg, options(cfg, "run"));
  EXPECT_EQ(t->data().train.size(), 8u);
  EXPECT_EQ(t->run(), train::RunOutcome::finished);
  const fs::path ckpt = t->run_dir().checkpoint(12);
  const io::Checkpoint ck = io::load_checkpoint(ckpt);
  EXPECT_EQ(ck.model_type, "stylegan2");
  const auto params = names(ck.model.parameters);
  for (const auto& n : params)
    EXPECT_TRUE(n.rfind("G.", 0) == 0 || n.rfind("D_M.", 0) == 0 || n.rfind("D_H.", 0) == 0 ||
                n.rfind("D_MH.", 0) == 0)
        << n;
  EXPECT_TRUE(has(params, "G.mapping.embed.weight"));
  EXPECT_TRUE(has(params, "G.synthesis.b4.const"));
  EXPECT_TRUE(has(params, "G.synthesis.b16.conv0.weight"));
  EXPECT_TRUE(has(params, "D_MH.b16.fromrgb.weight"));
  EXPECT_TRUE(has(params, "D_H.mapping.fc0.weight"));
  const auto buffers = names(ck.model.buffers);
  EXPECT_TRUE(has(buffers, "G.mapping.w_avg"));
  EXPECT_TRUE(has(buffers, "geometry.params_sha256"));
  EXPECT_TRUE(has(buffers, "geometry.z_g_dim"));
  // G_ema: the same names and shapes as the model's G.* parameters.
  std::vector<std::string> g_params;
  for (const auto& [n, x] : ck.model.parameters)
    if (n.rfind("G.", 0) == 0) g_params.push_back(n);
  EXPECT_EQ(names(ck.ema.parameters), g_params);
  std::vector<std::string> opts;
  for (const auto& [n, s] : ck.optimizers) opts.push_back(n);
  EXPECT_EQ(opts, (std::vector<std::string>{"G", "D_M", "D_H", "D_MH"}));
  for (const auto& [n, x] : ck.model.buffers) {
    if (n == "geometry.params_sha256") {
      EXPECT_EQ(io::tensor_text(x), mesh_vae::GeometryGenerator::load(geometry_)->params_sha256());
    }
    if (n == "geometry.z_g_dim") {
      EXPECT_EQ(x.to_vector<int64_t>()[0], 32);
    }
  }
  for (const auto& [n, x] : ck.model.parameters)
    for (double v : x.to_double_vector()) ASSERT_TRUE(std::isfinite(v)) << n;
  // Every loss of the issue in stats.jsonl, finite.
  std::ifstream stats(t->run_dir().root() / "stats.jsonl");
  std::stringstream all;
  all << stats.rdbuf();
  for (const char* key : {"\"G\"", "\"D_M\"", "\"D_H\"", "\"D_MH\"", "\"r1_M\"", "\"r1_H\"", "\"r1_MH\"", "\"pl\""})
    EXPECT_NE(all.str().find(key), std::string::npos) << key << " not in " << all.str();
  EXPECT_EQ(all.str().find("nan"), std::string::npos) << all.str();
  fs::path grid;
  for (const auto& e : fs::directory_iterator(t->run_dir().root()))
    if (e.path().filename().string().rfind("samples-", 0) == 0) grid = e.path();
  ASSERT_FALSE(grid.empty());
  const io::ImageInfo gi = io::probe_image(grid);  // rows real M, G's M, real H, G's H of 4 subjects
  EXPECT_EQ(gi.width, 4 * kRes);
  EXPECT_EQ(gi.height, 4 * kRes);
  // G_ema moved towards G with the configured half-life: beta = 0.5^(batch / (kimg * 1000)).
  EXPECT_DOUBLE_EQ(t->ema_beta(), std::pow(0.5, 4.0 / 100.0));
  // The loader for the verbs gives G_ema back.
  const stylegan2::LoadedTexture loaded = stylegan2::load_texture_generator(ckpt);
  EXPECT_EQ(loaded.resolution, 16);
  EXPECT_EQ(loaded.z_g_dim, 32);
  EXPECT_EQ(loaded.params_sha256, io::tensors_sha256(ck.model.parameters));
}

TEST_F(TextureStageTest, ResumeIsBitExact) {
  test::expect_resume_is_bit_exact(
      [&](const Config& c, const std::string& name, const std::string& resume) {
        auto o = options(c, name);
        o.resume = resume;
        auto t = TextureTrainer::create(c, o);
        EXPECT_EQ(t->run(), train::RunOutcome::finished);
        return t->run_dir().checkpoint(c.get_int("train.steps"));
      },
      config({"train.steps=4"}), config({"train.steps=2"}));
}

TEST_F(TextureStageTest, ConditioningNoneRemovesEveryZgInput) {
  const Config cfg = config({"model.conditioning=none", "geometry=", "train.steps=2"});
  auto t = TextureTrainer::create(cfg, options(cfg, "none"));
  t->run();
  const io::Checkpoint ck = io::load_checkpoint(t->run_dir().checkpoint(2));
  const auto params = names(ck.model.parameters);
  for (const auto& n : params) {
    EXPECT_EQ(n.find("mapping.embed"), std::string::npos) << n;
    EXPECT_FALSE(n.rfind("D_", 0) == 0 && n.find(".mapping.") != std::string::npos) << n;
  }
  EXPECT_TRUE(has(params, "G.mapping.fc0.weight"));
  const Config zg = config({"train.steps=1"});
  auto tz = TextureTrainer::create(zg, options(zg, "zg"));
  EXPECT_LT(ck.model.parameters.size(), tz->gan().named_parameters().size());
  for (const auto& [n, x] : ck.model.buffers) {
    if (n == "geometry.z_g_dim") {
      EXPECT_EQ(x.to_vector<int64_t>()[0], 0);
    }
  }
  EXPECT_EQ(stylegan2::load_texture_generator(t->run_dir().checkpoint(2)).G->c_dim, 0);
}

TEST_F(TextureStageTest, BadInputsAreNamed) {
  test::expect_error([&] { TextureTrainer::create(config({"geometry="}), options(config(), "a")); },
                     {"geometry=CKPT", "model.conditioning=none"});
  test::expect_error([&] { TextureTrainer::create(config({"res=32"}), options(config(), "b")); },
                     {"no maps at resolution 32", "it has 16"});
  // A geometry model of another template (the built-in head's fixture, copied: opening it caches a hierarchy beside
  // it): both hashes named.
  const fs::path other = dir_ / "other_geometry.h5";
  fs::copy_file(kRoot / "tests/fixtures/geometry_d9cf066.h5", other);
  const std::string msg = test::error_message(
      [&] { TextureTrainer::create(config({"geometry=" + other.string()}), options(config(), "c")); });
  EXPECT_NE(msg.find("trained on template"), std::string::npos) << msg;
  EXPECT_NE(msg.find("has template"), std::string::npos) << msg;
}

TEST_F(TextureStageTest, GenerateWritesReproducibleMapsAndRecordsZt) {
  const Config cfg = config({"train.steps=2"});
  auto t = TextureTrainer::create(cfg, options(cfg, "gen"));
  t->run();
  const fs::path tex = t->run_dir().checkpoint(2);
  const std::string base = "generate --geometry '" + geometry_.string() + "' --texture '" + tex.string() +
                           "' --seed 3 --texture-truncation 0.7 --out ";
  const auto a = test::run_headforge(base + "'" + (dir_ / "a").string() + "'", dir_);
  ASSERT_EQ(a.code, 0) << a.err;
  const auto b = test::run_headforge(base + "'" + (dir_ / "b").string() + "'", dir_);
  ASSERT_EQ(b.code, 0) << b.err;
  for (const char* f : {"maps/melanin_M.exr", "maps/detail_H.png"}) {
    ASSERT_TRUE(fs::exists(dir_ / "a" / f)) << f;
    EXPECT_EQ(test::slurp(dir_ / "a" / f), test::slurp(dir_ / "b" / f)) << f;
  }
  const io::ImageInfo m = io::probe_image(dir_ / "a/maps/melanin_M.exr");
  EXPECT_EQ(m.channels, 3);
  EXPECT_EQ(m.width, 16);
  EXPECT_EQ(m.pixel_type, "float");
  const io::ImageInfo h = io::probe_image(dir_ / "a/maps/detail_H.png");
  EXPECT_EQ(h.channels, 1);
  EXPECT_EQ(h.pixel_type, "uint16");
  const mesh_vae::LatentFile l = mesh_vae::read_latent_file(dir_ / "a/latent.yaml");
  EXPECT_EQ(l.z_t.size(), 4u);
  EXPECT_DOUBLE_EQ(l.texture_truncation, 0.7);
  EXPECT_EQ(l.texture_params_sha256, io::tensors_sha256(io::load_checkpoint(tex).model.parameters));
  // --from keeps z_t bit-identical; resampling the nose changes z_g and hence the texture, z_t fixed.
  const auto c = test::run_headforge("generate --geometry '" + geometry_.string() + "' --texture '" + tex.string() +
                                         "' --texture-truncation 0.7 --from '" + (dir_ / "a/latent.yaml").string() +
                                         "' --resample-part nose --seed 9 --out '" + (dir_ / "c").string() + "'",
                                     dir_);
  ASSERT_EQ(c.code, 0) << c.err;
  const mesh_vae::LatentFile lc = mesh_vae::read_latent_file(dir_ / "c/latent.yaml");
  EXPECT_EQ(lc.z_t, l.z_t);
  EXPECT_NE(lc.z(), l.z());
  EXPECT_NE(test::slurp(dir_ / "c/maps/melanin_M.exr"), test::slurp(dir_ / "a/maps/melanin_M.exr"));
  // Not a texture checkpoint: exit 1 naming it.
  const auto bad = test::run_headforge("generate --geometry '" + geometry_.string() + "' --texture '" +
                                           geometry_.string() + "' --out '" + (dir_ / "d").string() + "'",
                                       dir_);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("not a texture generator"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace hf::stages
