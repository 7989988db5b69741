// The geometry verbs end to end (issue 6 "Verbs"): a tiny geometry model is trained once through `headforge train`
// on a hand-made dataset (a grid "head" whose 8 part blocks bulge by per-subject amounts, with two labels and one
// combination left out of the data), then generate / encode / --resample-part / eval run against it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "datasets/dataset/head_dataset.h"
#include "datasets/dataset/template_h5.h"
#include "framework/core/rng.h"
#include "framework/geometry/rigid_align.h"
#include "framework/io/hdf5/h5file.h"
#include "framework/io/image/image.h"
#include "framework/io/mesh/mesh.h"
#include "models/mesh_vae/latent_file.h"
#include "tests/support/cli_run.h"
#include "tests/support/grid_head.h"
#include "tests/support/source_root.h"
#include "tests/support/expect_has.h"

namespace hf {
namespace {

namespace fs = std::filesystem;
using test::run_headforge;

const fs::path kRoot = hf::test::source_root();
constexpr int64_t kNx = 24, kNy = 12, kSubjects = 48, kTest = 8;

// Subject s: every part block bulges along z by its own amount (a smooth bump inside the block); `age` old adds to
// the forehead's bulge, `gender` male widens the head. (age old, gender male) never occurs.
std::vector<float> subject_vertices(const data::HeadTemplate& t, int64_t s, int64_t age, int64_t gender) {
  Generator g(7, static_cast<uint64_t>(s));
  std::vector<double> amount(8);
  for (double& a : amount) a = g.normal() * 0.8;
  amount[4] += age ? 1.5 : 0.0;  // forehead
  std::vector<float> v;
  for (int64_t i = 0; i < t.num_vertices(); ++i) {
    const auto& p = t.mesh.positions[i];
    const int32_t part = t.vertex_part[i];
    const double bx = std::sin(M_PI * std::fmod(p[0], kNx / 4.0) / (kNx / 4.0)),
                 by = std::sin(M_PI * std::fmod(p[1], kNy / 2.0) / (kNy / 2.0));
    v.push_back(static_cast<float>(p[0] * (gender ? 1.1 : 1.0)));
    v.push_back(p[1]);
    v.push_back(static_cast<float>(p[2] + amount[part] * bx * by));
  }
  return v;
}

struct Labels {
  std::vector<int64_t> age, gender;
};

Labels labels_of() {
  Labels l;
  for (int64_t s = 0; s < kSubjects; ++s) {
    l.age.push_back(s % 2);
    l.gender.push_back(s % 2 == 0 ? (s / 2) % 2 : 0);
  }
  return l;
}

void write_dataset(const fs::path& file, const data::HeadTemplate& t) {
  const Labels l = labels_of();
  std::vector<float> verts;
  std::vector<std::string> ids;
  std::vector<uint8_t> split;
  for (int64_t s = 0; s < kSubjects; ++s) {
    const std::vector<float> raw = subject_vertices(t, s, l.age[s], l.gender[s]);
    std::vector<std::array<float, 3>> p(raw.size() / 3);
    std::memcpy(p.data(), raw.data(), raw.size() * sizeof(float));
    // Aligned to the template as `prepare` aligns every subject.
    const geometry::RigidTransform align = geometry::kabsch(p, t.mesh.positions);
    std::vector<float> v;
    for (const auto& x : p) {
      const std::array<float, 3> y = align.apply(x);
      v.insert(v.end(), y.begin(), y.end());
    }
    verts.insert(verts.end(), v.begin(), v.end());
    ids.push_back("s" + std::to_string(s));
    split.push_back(s >= kSubjects - kTest ? 1 : 0);
  }
  io::write_hdf5_atomically(file, [&](io::H5File& f) {
    f.set_attr("/", "format", data::kDatasetFormat);
    f.set_attr("/", "version", data::kDatasetVersion);
    f.set_attr("/", "synthetic", int64_t{1});
    f.set_attr("/", "attribution", "hand-made test grid");
    data::write_template_h5(f, "/template", t);
    f.write("/vertices", Tensor::from_vector<float>(verts, {kSubjects, t.num_vertices(), 3}));
    f.write_strings("/ids", ids);
    f.write("/split", Tensor::from_vector<uint8_t>(split, {kSubjects}));
    f.write("/labels/age", Tensor::from_vector<int64_t>(l.age, {kSubjects}), io::H5File::Stored::int32);
    f.set_attr("/labels/age", "classes", std::vector<std::string>{"young", "old"});
    f.write("/labels/gender", Tensor::from_vector<int64_t>(l.gender, {kSubjects}), io::H5File::Stored::int32);
    f.set_attr("/labels/gender", "classes", std::vector<std::string>{"female", "male"});
  });
}

class GeometryVerbs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("hf-GeometryVerbs-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    tmpl_ = new data::HeadTemplate(test::grid_template(kNx, kNy));
    write_dataset(dir_ / "data.h5", *tmpl_);
    // The small config cut down to the grid so that 200 steps fit the data in seconds: one hierarchy level, narrow
    // layers, no control loss.
    const auto r = run_headforge("train '" + (kRoot / "configs/small/geometry.yaml").string() + "' 'data=" +
                                     (dir_ / "data.h5").string() + "' train.epochs=0 train.steps=200 train.batch=16 "
                                     "optim.lr=0.01 schedule.lr_decay=1 loss.control_weight=0 'model.full_factors=[4]' "
                                     "'model.part_factors=[2]' 'model.encoder_channels=[8]' "
                                     "'model.decoder_channels=[16]' model.cheb_k=3 train.checkpoint_every=0 --quiet "
                                     "--out '" + (dir_ / "run").string() + "'",
                                 kRoot);
    train_err_ = new std::string(r.err);
    ckpt_ = dir_ / "run" / "checkpoints" / "latest.h5";
  }
  static void TearDownTestSuite() {
    fs::remove_all(dir_);
    delete tmpl_;
    delete train_err_;
  }
  void SetUp() override { ASSERT_TRUE(fs::is_regular_file(ckpt_)) << *train_err_; }

  static std::string geometry() { return "--geometry '" + ckpt_.string() + "'"; }
  static fs::path out(const std::string& name) { return dir_ / name; }

  static fs::path dir_, ckpt_;
  static data::HeadTemplate* tmpl_;
  static std::string* train_err_;
};

fs::path GeometryVerbs::dir_, GeometryVerbs::ckpt_;
data::HeadTemplate* GeometryVerbs::tmpl_ = nullptr;
std::string* GeometryVerbs::train_err_ = nullptr;

TEST_F(GeometryVerbs, GenerateWritesATemplateMeshAndItsLatent) {
  auto r = run_headforge("generate " + geometry() + " --out '" + out("g1").string() + "' --seed 5", kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  const io::TriMesh m = io::read_mesh(out("g1") / "mesh.obj");
  EXPECT_EQ(io::topology_mismatch(m, tmpl_->mesh), "");
  EXPECT_EQ(m.uvs.size(), tmpl_->mesh.uvs.size());
  const mesh_vae::LatentFile l = mesh_vae::read_latent_file(out("g1") / "latent.yaml");
  EXPECT_EQ(l.source, "generate");
  ASSERT_EQ(l.z_g.size(), data::part_names().size());
  EXPECT_EQ(l.z_g[6].first, "nose");
  EXPECT_EQ(l.seed, 5u);
  EXPECT_FALSE(l.params_sha256.empty());
  EXPECT_EQ(l.template_hash, data::template_hash(*tmpl_));
  // The same seed gives the same head.
  r = run_headforge("generate " + geometry() + " --out '" + out("g1b").string() + "' --seed 5", kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(test::slurp(out("g1") / "mesh.obj"), test::slurp(out("g1b") / "mesh.obj"));
  EXPECT_EQ(mesh_vae::read_latent_file(out("g1b") / "latent.yaml").z(), l.z());
}

TEST_F(GeometryVerbs, PreviewRendersTheHeadBesideItsMesh) {
  auto r = run_headforge("generate " + geometry() + " --out '" + out("p").string() + "' --seed 5 --preview", kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  const Tensor img = io::read_image(out("p") / "preview.png");
  ASSERT_EQ(img.shape(), (Shape{3, 256, 512}));  // front and three-quarter views, 256^2 each
  // The head covers part of each view: pixels other than the white background on both halves.
  const std::vector<float> v = img.to_vector<float>();
  int64_t covered[2] = {0, 0};
  for (int64_t y = 0; y < 256; ++y)
    for (int64_t x = 0; x < 512; ++x)
      if (v[static_cast<size_t>(y * 512 + x)] < 0.98f) ++covered[x / 256];
  EXPECT_GT(covered[0], 256 * 256 / 50);
  EXPECT_GT(covered[1], 256 * 256 / 50);
  // Same head as without --preview, and no preview unless asked.
  r = run_headforge("generate " + geometry() + " --out '" + out("np").string() + "' --seed 5", kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(test::slurp(out("p") / "mesh.obj"), test::slurp(out("np") / "mesh.obj"));
  EXPECT_FALSE(fs::exists(out("np") / "preview.png"));
}

TEST_F(GeometryVerbs, CountMakesNumberedFoldersAndKeepsSampleZero) {
  auto r = run_headforge("generate " + geometry() + " --out '" + out("many").string() + "' --seed 5 --count 3 "
                         "--truncation 0.5",
                         kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* d : {"0000", "0001", "0002"}) EXPECT_TRUE(fs::is_regular_file(out("many") / d / "mesh.obj")) << d;
  EXPECT_FALSE(fs::exists(out("many") / "0003"));
  EXPECT_NE(test::slurp(out("many") / "0000" / "mesh.obj"), test::slurp(out("many") / "0001" / "mesh.obj"));
  r = run_headforge("generate " + geometry() + " --out '" + out("one").string() + "' --seed 5 --truncation 0.5", kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(mesh_vae::read_latent_file(out("one") / "latent.yaml").z(),
            mesh_vae::read_latent_file(out("many") / "0000" / "latent.yaml").z());
}

TEST_F(GeometryVerbs, ClassFlagsAreCheckedAndAbsentCombinationsFallBack) {
  auto r = run_headforge("generate " + geometry() + " --out '" + out("c").string() + "' --class height=tall", kRoot);
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "unknown label 'height'");
  EXPECT_HAS(r.err, "age, gender");
  r = run_headforge("generate " + geometry() + " --out '" + out("c").string() + "' --class age=ancient", kRoot);
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "young, old");
  r = run_headforge("generate " + geometry() + " --out '" + out("c").string() + "' --class age", kRoot);
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "label=class");
  EXPECT_FALSE(fs::exists(out("c")));
  // Present: no warning; absent: a warning and a head all the same.
  r = run_headforge("generate " + geometry() + " --out '" + out("c1").string() + "' --class age=old", kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  r = run_headforge("generate " + geometry() + " --out '" + out("c2").string() + "' --class gender=male --class age=old",
                    kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_HAS(r.err, "warning");
  EXPECT_HAS(r.err, "absent");
  const mesh_vae::LatentFile l = mesh_vae::read_latent_file(out("c2") / "latent.yaml");
  ASSERT_EQ(l.classes.size(), 2u);
  EXPECT_EQ(l.classes[0], (std::pair<std::string, std::string>{"age", "old"}));
}

TEST_F(GeometryVerbs, EncodeThenDecodeOfATrainingMeshIsCloseToIt) {
  const data::GeometryData d = data::read_geometry_data(dir_ / "data.h5");
  const std::vector<float> all = d.vertices.to_vector<float>();
  const int64_t V = tmpl_->num_vertices();
  // Subject 3, moved by a rigid transform the encoder must undo.
  io::TriMesh m = tmpl_->mesh;
  const double a = 0.3, c = std::cos(a), s = std::sin(a);
  for (int64_t i = 0; i < V; ++i) {
    const float* p = &all[(3 * V + i) * 3];
    m.positions[i] = {static_cast<float>(c * p[0] - s * p[2] + 5.0), p[1] - 2.f, static_cast<float>(s * p[0] + c * p[2])};
  }
  io::write_obj(out("subject3.obj"), m);
  auto r = run_headforge("encode " + geometry() + " --mesh '" + out("subject3.obj").string() + "' --out '" +
                             out("subject3.yaml").string() + "'",
                         kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(mesh_vae::read_latent_file(out("subject3.yaml")).source, "encode");
  r = run_headforge("generate " + geometry() + " --from '" + out("subject3.yaml").string() + "' --out '" +
                        out("decoded3").string() + "'",
                    kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  const io::TriMesh back = io::read_mesh(out("decoded3") / "mesh.obj");
  // Mean per-vertex error against the subject, and the subject's own distance from the training mean.
  double err = 0.0, spread = 0.0;
  const std::vector<int64_t> train = d.indices(0);
  for (int64_t i = 0; i < V; ++i) {
    double mean[3] = {0, 0, 0};
    for (int64_t t : train)
      for (int k = 0; k < 3; ++k) mean[k] += all[(t * V + i) * 3 + k] / static_cast<double>(train.size());
    double e2 = 0.0, s2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double x = all[(3 * V + i) * 3 + k];
      e2 += (back.positions[i][k] - x) * (back.positions[i][k] - x);
      s2 += (mean[k] - x) * (mean[k] - x);
    }
    err += std::sqrt(e2) / static_cast<double>(V);
    spread += std::sqrt(s2) / static_cast<double>(V);
  }
  EXPECT_LT(err, 0.5 * spread) << "reconstruction " << err << " cm, subject's distance from the mean " << spread << " cm";
}

TEST_F(GeometryVerbs, EncodeRefusesAMeshOfAnotherTopology) {
  io::TriMesh m = tmpl_->mesh;
  m.faces.pop_back();
  m.face_uvs.pop_back();
  io::write_obj(out("wrong.obj"), m);
  auto r = run_headforge("encode " + geometry() + " --mesh '" + out("wrong.obj").string() + "' --out '" +
                             out("wrong.yaml").string() + "'",
                         kRoot);
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "wrong.obj");
  EXPECT_HAS(r.err, "topology");
  EXPECT_FALSE(fs::exists(out("wrong.yaml")));
  r = run_headforge("encode " + geometry() + " --mesh '" + out("none.obj").string() + "' --out '" +
                        out("wrong.yaml").string() + "'",
                    kRoot);
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "none.obj");
}

// The lines of a latent file's z_g block of `part`.
std::string block_line(const fs::path& file, const std::string& part) {
  std::istringstream in(test::slurp(file));
  for (std::string line; std::getline(in, line);)
    if (line.rfind("  " + part + ":", 0) == 0) return line;
  return "";
}

TEST_F(GeometryVerbs, ResamplePartKeepsEveryOtherBlockBitIdentical) {
  auto r = run_headforge("generate " + geometry() + " --out '" + out("base").string() + "' --seed 2 --class age=old",
                         kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_headforge("generate " + geometry() + " --from '" + (out("base") / "latent.yaml").string() +
                        "' --resample-part nose --seed 9 --out '" + out("edited").string() + "'",
                    kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  const mesh_vae::LatentFile a = mesh_vae::read_latent_file(out("base") / "latent.yaml");
  const mesh_vae::LatentFile b = mesh_vae::read_latent_file(out("edited") / "latent.yaml");
  EXPECT_EQ(b.source, "resample");
  EXPECT_EQ(b.resampled_part, "nose");
  EXPECT_EQ(b.classes, a.classes);  // the classes recorded in the latent file
  ASSERT_EQ(a.z_g.size(), b.z_g.size());
  for (size_t p = 0; p < a.z_g.size(); ++p) {
    const auto& [name, block] = a.z_g[p];
    SCOPED_TRACE(name);
    ASSERT_EQ(block.size(), b.z_g[p].second.size());
    const bool same = std::memcmp(block.data(), b.z_g[p].second.data(), block.size() * sizeof(float)) == 0;
    EXPECT_EQ(same, name != "nose");
    if (name != "nose") {
      EXPECT_EQ(block_line(out("base") / "latent.yaml", name), block_line(out("edited") / "latent.yaml", name));
    }
  }
  r = run_headforge("generate " + geometry() + " --from '" + (out("base") / "latent.yaml").string() +
                        "' --resample-part snout --out '" + out("bad").string() + "'",
                    kRoot);
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "snout");
  EXPECT_HAS(r.err, "cheeks, chin, ears, eyes, forehead, lips, nose, rest_of_head");
  r = run_headforge("generate " + geometry() + " --resample-part nose --out '" + out("bad").string() + "'", kRoot);
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "--from");
  r = run_headforge("generate " + geometry() + " --from '" + (out("base") / "latent.yaml").string() +
                        "' --class age=young --out '" + out("bad").string() + "'",
                    kRoot);
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "--resample-part");
  EXPECT_FALSE(fs::exists(out("bad")));
}

TEST_F(GeometryVerbs, EvalReconstructionJson) {
  auto r = run_headforge("eval reconstruction " + geometry() + " --data '" + (dir_ / "data.h5").string() +
                             "' --json --error-map '" + out("err.png").string() + "' --res 32",
                         kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // pure JSON on stdout
  EXPECT_EQ(j["metric"], "reconstruction");
  EXPECT_EQ(j["split"], "test");
  EXPECT_EQ(j["subjects"], kTest);
  EXPECT_GT(j["mean_cm"].get<double>(), 0.0);
  EXPECT_NEAR(j["mean_mm"].get<double>(), 10.0 * j["mean_cm"].get<double>(), 1e-9);
  ASSERT_EQ(j["parts"].size(), 8u);
  EXPECT_TRUE(j["parts"]["nose"].contains("mean_mm"));
  EXPECT_GT(j["nearest_neighbour_mm"].get<double>(), 0.0);
  EXPECT_EQ(j["reference_subjects"], kSubjects - kTest);
  EXPECT_TRUE(fs::is_regular_file(out("err.png")));
  r = run_headforge("eval reconstruction " + geometry() + " --data '" + out("none.h5").string() + "' --json", kRoot);
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "none.h5");
  EXPECT_TRUE(r.out.empty());
}

TEST_F(GeometryVerbs, EvalPartControlAndClassSamplesJson) {
  auto r = run_headforge("eval part-control " + geometry() + " --data '" + (dir_ / "data.h5").string() +
                             "' --samples 4 --json",
                         kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["parts"].size(), 8u);
  EXPECT_GT(j["parts"]["nose"]["inside_mm"].get<double>(), 0.0);
  EXPECT_GE(j["max_ratio"].get<double>(), j["mean_ratio"].get<double>());
  r = run_headforge("eval class-samples " + geometry() + " --data '" + (dir_ / "data.h5").string() +
                        "' --samples 8 --json",
                    kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["classes"].size(), 4u);  // age young/old, gender female/male
  EXPECT_EQ(j["classes"][0]["label"], "age");
  EXPECT_TRUE(j["classes"][0].contains("to_nearest_other_mean_mm"));
  r = run_headforge("eval lip-hue --json", kRoot);  // landed: --pipeline and --data are required
  EXPECT_EQ(r.code, 2);
  EXPECT_HAS(r.err, "--pipeline");
}

}  // namespace
}  // namespace hf
