// Stage `geometry` (issue 6; spec §2.2) on a hand-made grid dataset: the configs load, a run is bit-exactly resumable,
// training drives the loss down and encode-then-decode reconstructs a training mesh, the checkpoint is
// self-contained (template, labels, latent statistics) and bad data stops with a message naming it.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "experiments/stages/geometry_train.h"
#include "datasets/dataset/template_h5.h"
#include "experiments/stages/stages.h"
#include "framework/autograd/grad_mode.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/config/training.h"
#include "framework/io/hdf5/h5file.h"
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

class GeometryStageTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    register_all();
    data_ = dir_ / "grid.h5";
    test::write_grid_dataset(data_, 16, 8, 20, 7);  // 16 training subjects, 4 test
  }

  // The small config shrunk to the grid: K 3, batch 4 (4 steps per epoch), C from the start.
  Config config(std::vector<std::string> extra = {}) const {
    std::vector<std::string> o{"data=" + data_.string(), "model.cheb_k=3", "train.batch=4", "train.epochs=0",
                               "train.checkpoint_every=3", "train.keep_last=5", "loss.control_weight=0.01"};
    o.insert(o.end(), extra.begin(), extra.end());
    return load_training_config(kRoot / "configs/small/geometry.yaml", o);
  }

  train::TrainerOptions options(const Config& cfg, const std::string& out) const {
    return test::trainer_options(cfg, "geometry", dir_ / out);
  }

  fs::path data_;
};

TEST_F(GeometryStageTest, ConfigsLoad) {
  const Config small = load_training_config(kRoot / "configs/small/geometry.yaml");
  EXPECT_EQ(small.type_of(""), "geometry");
  EXPECT_EQ(small.type_of("model"), "part_vae");
  EXPECT_EQ(small.get_int("train.epochs"), 15);
  const Config paper = load_training_config(kRoot / "configs/paper/geometry.yaml");
  EXPECT_EQ(paper.get_int("model.cheb_k"), 6);
  EXPECT_EQ(paper.get_int("model.part_latent"), 8);
  EXPECT_EQ(paper.get_int("train.epochs"), 73);
  EXPECT_DOUBLE_EQ(paper.get_double("loss.control_growth"), 1.1);
  EXPECT_DOUBLE_EQ(paper.get_double("schedule.lr_decay"), 0.99);
  test::expect_error([&] { load_training_config(kRoot / "configs/small/geometry.yaml", {"model.encoder_channels=[8]"}); },
                     {"model.encoder_channels", "part_factors"});
}

TEST_F(GeometryStageTest, EpochsSetTheStepsAndTheSchedules) {
  const Config cfg = config({"train.epochs=3"});
  auto t = GeometryTrainer::create(cfg, options(cfg, "run"));
  EXPECT_EQ(t->steps_per_epoch(), 4);
  EXPECT_EQ(t->options().steps, 12);
  EXPECT_DOUBLE_EQ(t->learning_rate_at(3), cfg.get_double("optim.lr"));
  EXPECT_DOUBLE_EQ(t->learning_rate_at(4), cfg.get_double("optim.lr") * cfg.get_double("schedule.lr_decay"));
  EXPECT_DOUBLE_EQ(t->control_weight_at(9), 0.01 * std::pow(cfg.get_double("loss.control_growth"), 2));
}

TEST_F(GeometryStageTest, ResumeIsBitExact) {
  // Batch 8: two steps per epoch, so the run crosses epochs (the schedules) and the resume point is mid-run.
  test::expect_resume_is_bit_exact(
      [&](const Config& c, const std::string& name, const std::string& resume) {
        auto o = options(c, name);
        o.resume = resume;
        auto t = GeometryTrainer::create(c, o);
        EXPECT_EQ(t->run(), train::RunOutcome::finished);
        return t->run_dir().checkpoint(c.get_int("train.steps"));
      },
      config({"train.steps=4", "train.batch=8", "train.checkpoint_every=0"}),
      config({"train.steps=2", "train.batch=8", "train.checkpoint_every=0"}));
}

TEST_F(GeometryStageTest, TrainsAndReconstructsATrainingMesh) {
  // One hierarchy level (128 -> 32 vertices) and no control loss, so a short run fits the 16 training meshes.
  const Config cfg = config({"train.steps=150", "train.batch=16", "optim.lr=0.005", "schedule.lr_decay=1",
                             "loss.control_weight=0", "train.checkpoint_every=0", "model.full_factors=[4]",
                             "model.part_factors=[2]", "model.encoder_channels=[8]", "model.decoder_channels=[16]"});
  auto t = GeometryTrainer::create(cfg, options(cfg, "run"));
  t->run();
  mesh_vae::GeometryGenerator& m = t->geometry();
  NoGradGuard ng;
  const std::vector<int64_t> train = t->data().indices(0);
  const Tensor v = index_select(t->data().vertices, 0, Tensor::from_vector<int64_t>(train, {16}));
  const Tensor recon = m.vae().unstandardise(m.vae().decode(m.encode_means(v)));
  // Mean per-vertex distance against the spread of the data around its mean mesh.
  auto per_vertex = [](const Tensor& a, const Tensor& b) { return mean(sqrt(sum(square(a - b), {2}))).item(); };
  const double err = per_vertex(recon, v);
  const double spread = per_vertex(v, mean(v, {0}, true) + Tensor::zeros(v.shape()));
  EXPECT_LT(err, 0.3 * spread) << "reconstruction " << err << " cm, spread " << spread << " cm";
}

TEST_F(GeometryStageTest, CheckpointIsSelfContained) {
  const Config cfg = config({"train.steps=3"});
  auto t = GeometryTrainer::create(cfg, options(cfg, "run"));
  t->run();
  const fs::path ckpt = t->run_dir().checkpoint(3);
  auto m = mesh_vae::GeometryGenerator::load(ckpt);
  EXPECT_EQ(data::template_hash(m->head_template()), data::template_hash(t->data().tmpl));
  EXPECT_EQ(m->head_template().attribution, "test grid");
  ASSERT_EQ(m->labels().size(), 2u);
  EXPECT_EQ(m->vae().latent_dim(), 32);
  EXPECT_TRUE(m->has_group("all"));
  EXPECT_TRUE(m->has_group("gender=male"));
  EXPECT_TRUE(m->has_group("age=old,gender=female"));
  EXPECT_EQ(m->class_statistics("all").count, 16);
  EXPECT_EQ(m->class_statistics("gender=male").count + m->class_statistics("gender=female").count, 16);
  test::expect_error([&] { m->class_statistics("gender=other"); }, {"gender=other", "all", "gender=male"});
  // The loaded model encodes like the trained one, and its statistics are the training subjects' means.
  const std::vector<int64_t> train = t->data().indices(0);
  const Tensor v = index_select(t->data().vertices, 0, Tensor::from_vector<int64_t>(train, {16}));
  const Tensor mu = m->encode_means(v);
  EXPECT_EQ(mu.to_vector<float>(), t->geometry().encode_means(v).to_vector<float>());
  test::expect_values(to_dtype(Tensor::from_vector<float>(m->class_statistics("all").mean, {m->latent_dim()}), DType::f64),
                      to_dtype(mean(mu, {0}), DType::f64).to_vector<double>(), 1e-5);
}

TEST_F(GeometryStageTest, BadDataStopsWithAMessage) {
  const Config none = config({"data="});
  test::expect_error([&] { GeometryTrainer::create(none, options(none, "a")); }, {"geometry", "data=FILE.h5"});
  // A non-finite vertex names its subject.
  const fs::path bad = dir_ / "nan.h5";
  test::write_grid_dataset(bad, 16, 8, 6, 3);
  {
    // Rewrite /vertices with a NaN in subject s2.
    data::GeometryData d = data::read_geometry_data(bad);
    Tensor v = d.vertices.contiguous_copy();
    v.data<float>()[2 * 128 * 3 + 5] = std::nanf("");
    io::write_hdf5_atomically(bad, [&](io::H5File& out) {
      out.set_attr("/", "format", data::kDatasetFormat);
      out.set_attr("/", "version", data::kDatasetVersion);
      data::write_template_h5(out, "/template", d.tmpl);
      out.write("/vertices", v);
      out.write_strings("/ids", d.ids);
      out.write("/split", Tensor::from_vector<uint8_t>(d.split, {6}));
    });
  }
  const Config cfg = config({"data=" + bad.string()});
  test::expect_error([&] { GeometryTrainer::create(cfg, options(cfg, "b")); }, {"nan.h5", "/vertices", "subject s2"});
}

TEST_F(GeometryStageTest, TrainVerbRunsTheStage) {
  const auto r = test::run_headforge(
      "train '" + (kRoot / "configs/small/geometry.yaml").string() + "' data='" + data_.string() +
          "' model.cheb_k=2 train.epochs=1 train.batch=8 --quiet --out '" + (dir_ / "cli").string() + "'",
      dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find((dir_ / "cli").string()), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "cli/checkpoints/ckpt-2.h5"));  // 16 training subjects / batch 8
  const auto bad = test::run_headforge(
      "train '" + (kRoot / "configs/small/geometry.yaml").string() + "' --quiet --out '" + (dir_ / "x").string() + "'",
      dir_);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("data=FILE.h5"), std::string::npos) << bad.err;
}

// Not a check: the small config's seconds per step on a 96 x 44 grid (4224 vertices, the built-in template's size
// was 4225 before its crown cap), for docs/geometry.md. Run with --gtest_also_run_disabled_tests.
TEST_F(GeometryStageTest, DISABLED_SmallConfigStepTime) {
  const fs::path big = dir_ / "big.h5";
  test::write_grid_dataset(big, 96, 44, 40, 11);
  const Config cfg = load_training_config(kRoot / "configs/small/geometry.yaml",
                                          {"data=" + big.string(), "train.epochs=0", "train.steps=6",
                                           "train.checkpoint_every=0"});
  auto t = GeometryTrainer::create(cfg, options(cfg, "big"));
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  t->run();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  // CPU seconds tell the cost on a busy machine; wall seconds what a user waits.
  std::printf("small config, V = 4224, batch 16: %.2f s wall, %.2f s CPU per step (6 steps + final checkpoint)\n",
              s / 6, cpu / 6);
}

}  // namespace
}  // namespace hf::stages
