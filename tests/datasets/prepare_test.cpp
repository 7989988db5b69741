// `prepare` on a tiny hand-made scan set: every dataset with its documented shape and dtype, A exact on <= K
// training subjects, alignment, split; every validation problem alone and all at once, with nothing written.
#include "datasets/prepare/prepare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "datasets/dataset/head_dataset.h"
#include "datasets/dataset/map_data.h"
#include "framework/geometry/rigid_align.h"
#include "framework/core/error.h"
#include "framework/io/hdf5/h5file.h"
#include "framework/io/image/image.h"
#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"
#include "tests/support/tiny_scan_set.h"

namespace hf::data {
namespace {

namespace fs = std::filesystem;
using Shape = std::vector<int64_t>;

class PrepareTest : public test::TempDirTest {
 public:  // the damage lambdas of the validation cases reach in
  fs::path scans() const { return dir_ / "scans"; }
  fs::path out() const { return dir_ / "out" / "data.h5"; }
  void make(const test::TinyScanSetOptions& o = {}) {
    set_ = test::write_tiny_scan_set(scans(), o);
    fs::create_directories(dir_ / "out");
  }
  void edit_manifest(const std::string& from, const std::string& to) const {
    std::ifstream is(scans() / "manifest.yaml");
    std::stringstream ss;
    ss << is.rdbuf();
    std::string m = ss.str();
    const size_t pos = m.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    m.replace(pos, from.size(), to);
    std::ofstream(scans() / "manifest.yaml") << m;
  }
  // Nothing at all in the output folder (no temporary file either).
  void expect_nothing_written() const {
    EXPECT_TRUE(fs::is_empty(dir_ / "out")) << "the output folder should be empty";
  }
  PrepareOptions small() const {
    PrepareOptions o;
    o.resolutions = {16, 32};
    return o;
  }
  ScanSet set_;
};

TEST_F(PrepareTest, WritesEveryDatasetWithItsShape) {
  test::TinyScanSetOptions so;
  so.with_alpha = so.with_M = true;
  make(so);
  prepare_dataset(scans(), out(), small());
  const io::H5File f = io::H5File::open(out());
  const int64_t S = 6, V = 36;
  EXPECT_EQ(f.attr_string("/", "format"), "headforge-dataset");
  EXPECT_EQ(f.attr_int("/", "version"), 1);
  EXPECT_EQ(f.attr_int("/", "synthetic"), 1);
  EXPECT_EQ(f.attr_string("/", "attribution"), "tiny test set, CC0");
  EXPECT_EQ(f.attr_string("/", "source"), "tiny");
  EXPECT_EQ(f.shape("/vertices"), (Shape{S, V, 3}));
  EXPECT_EQ(f.shape("/alignment/rotation"), (Shape{S, 3, 3}));
  EXPECT_EQ(f.shape("/alignment/translation"), (Shape{S, 3}));
  EXPECT_EQ(f.read_strings("/ids").size(), 6u);
  EXPECT_EQ(f.read("/split").dtype(), DType::u8);
  EXPECT_EQ(f.attr_strings("/labels/age", "classes"), (std::vector<std::string>{"young", "adult", "old"}));
  EXPECT_EQ(f.read("/labels/gender").to_vector<int64_t>(), (std::vector<int64_t>{0, 1, 0, 1, 0, 1}));
  EXPECT_EQ(f.read("/alphas").to_vector<double>(), (std::vector<double>{0.5, 2.0}));
  for (int64_t R : {16, 32}) {
    const std::string g = "/maps/" + std::to_string(R);
    for (const auto& [name, c] : std::vector<std::pair<std::string, int64_t>>{
             {"C", 3}, {"A", 3}, {"H", 1}, {"M", 3}, {"S", 1}, {"N", 3}, {"displacement", 1}}) {
      EXPECT_EQ(f.shape(g + "/" + name), (Shape{S, R, R, c})) << g << "/" << name;
      EXPECT_EQ(f.read(g + "/" + name).dtype(), DType::f32) << name;
    }
    EXPECT_EQ(f.shape(g + "/A_alpha"), (Shape{S, 2, R, R, 3}));
    for (const auto& m : mask_names()) {
      const Tensor t = f.read("/masks/" + std::to_string(R) + "/" + m);
      EXPECT_EQ(t.dtype(), DType::u8);
      EXPECT_EQ(t.shape(), (Shape{R, R}));
    }
    const Shape pc = f.shape("/pca/" + std::to_string(R) + "/components");
    EXPECT_EQ(pc.size(), 2u);
    EXPECT_EQ(pc[1], R * R * 3);
    EXPECT_EQ(f.shape("/pca/" + std::to_string(R) + "/mean"), (Shape{R * R * 3}));
    EXPECT_GT(f.attr_double("/normalisation/" + std::to_string(R), "high_frequency_scale"), 0.0);
    EXPECT_EQ(f.attr_int(g, "displacement_from_normals"), S);
    // Value ranges: C, H, S, M in [0, 1]; N unit vectors.
    for (const char* name : {"C", "H", "S", "M"})
      for (float v : f.read(g + "/" + name).to_vector<float>()) {
        ASSERT_GE(v, 0.f) << name;
        ASSERT_LE(v, 1.f) << name;
      }
    auto n = f.read(g + "/N").to_vector<float>();
    for (size_t i = 0; i < n.size(); i += 3) ASSERT_NEAR(n[i] * n[i] + n[i + 1] * n[i + 1] + n[i + 2] * n[i + 2], 1.0, 1e-4);
  }
  // The reader the training stages use accepts it; the template and its hash travel.
  const GeometryData d = read_geometry_data(out());
  EXPECT_EQ(d.num_subjects(), S);
  EXPECT_EQ(template_hash(d.tmpl), template_hash(set_.tmpl));
  EXPECT_EQ(d.ids[0], "s1000");
}

// The texture stages' reader: maps channels first, the C_alpha family, masks, split and texel size.
TEST_F(PrepareTest, MapDataReadsTheMapsChannelsFirst) {
  test::TinyScanSetOptions so;
  so.with_alpha = so.with_M = true;
  make(so);
  prepare_dataset(scans(), out(), small());
  const MapData d = read_map_data(out(), 16, {"M", "H", "A_alpha"});
  EXPECT_EQ(d.num_subjects(), 6);
  EXPECT_EQ(d.map("M").shape(), (Shape{6, 3, 16, 16}));
  EXPECT_EQ(d.map("H").shape(), (Shape{6, 1, 16, 16}));
  EXPECT_EQ(d.map("A_alpha").shape(), (Shape{6, 2, 3, 16, 16}));
  EXPECT_EQ(d.alphas, (std::vector<double>{0.5, 2.0}));
  EXPECT_EQ(d.masks.size(), 5u);
  EXPECT_GT(d.texel_cm, 0.0);
  EXPECT_EQ(d.template_hash, template_hash(set_.tmpl));
  // Channels first: texel (row 3, column 5) of subject 2's M, channel 1, is the stored [2, 3, 5, 1].
  const io::H5File f = io::H5File::open(out());
  const std::vector<float> stored = f.read("/maps/16/M").to_vector<float>();
  const std::vector<float> read = d.map("M").to_vector<float>();
  EXPECT_EQ(read[((2 * 3 + 1) * 16 + 3) * 16 + 5], stored[((2 * 16 + 3) * 16 + 5) * 3 + 1]);
  EXPECT_EQ(map_resolutions(f), (std::vector<int64_t>{16, 32}));
  test::expect_error([&] { read_map_data(out(), 64, {"M"}); }, {"data.h5", "resolution 64", "16, 32", "--res 64"});
  test::expect_error([&] { (void)d.map("C"); }, {"/maps/16/C", "not read"});
}

TEST_F(PrepareTest, MapDataWithoutAlphaFamilySaysSo) {
  make();
  prepare_dataset(scans(), out(), small());
  test::expect_error([&] { read_map_data(out(), 16, {"A_alpha"}); }, {"data.h5", "/maps/16/A_alpha", "C_alpha"});
  test::expect_error([&] { read_map_data(out(), 16, {"Q"}); }, {"data.h5", "'Q'"});
}

TEST_F(PrepareTest, AIsExactOnFewTrainingSubjectsAndAlignmentUndoesTheMotion) {
  make();
  PrepareOptions o;
  o.resolutions = {32};
  prepare_dataset(scans(), out(), o);
  const io::H5File f = io::H5File::open(out());
  const auto split = f.read("/split").to_vector<uint8_t>();
  int tests = 0;
  for (auto s : split) tests += s;
  EXPECT_EQ(tests, 1);  // round(0.1 * 6) = 1
  const auto C = f.read("/maps/32/C").to_vector<float>(), A = f.read("/maps/32/A").to_vector<float>();
  const size_t D = 32 * 32 * 3;
  double train_err = 0, test_err = 0;
  for (size_t s = 0; s < 6; ++s)
    for (size_t i = 0; i < D; ++i) {
      const double e = std::fabs(C[s * D + i] - A[s * D + i]);
      (split[s] ? test_err : train_err) = std::max(split[s] ? test_err : train_err, e);
    }
  EXPECT_LT(train_err, 1e-4);  // 5 training subjects <= 15 components: reproduced exactly
  EXPECT_GT(test_err, 1e-3);   // the held-out subject is not
  // Vertices: the subjects are rigid motions of the template plus a bulge of at most 0.05 * s cm.
  const auto v = f.read("/vertices").to_vector<float>();
  for (size_t s = 0; s < 6; ++s) {
    double worst = 0;
    for (size_t k = 0; k < 36; ++k)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::fabs(static_cast<double>(v[(s * 36 + k) * 3 + c]) - set_.tmpl.mesh.positions[k][c]));
    EXPECT_LT(worst, 0.05 * s + 1e-3) << s;
  }
  auto r = f.read("/alignment/rotation").to_vector<float>();
  for (size_t s = 0; s < 6; ++s) {
    const float* m = r.data() + s * 9;
    const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
    EXPECT_NEAR(det, 1.0, 1e-5);
  }
}

TEST_F(PrepareTest, ManifestSplitAndGivenDisplacementAreUsed) {
  test::TinyScanSetOptions so;
  so.with_splits = so.with_displacement = true;
  make(so);
  PrepareOptions o;
  o.resolutions = {16};
  prepare_dataset(scans(), out(), o);
  const io::H5File f = io::H5File::open(out());
  EXPECT_EQ(f.read("/split").to_vector<uint8_t>(), (std::vector<uint8_t>{0, 0, 1, 0, 0, 1}));
  EXPECT_EQ(f.attr_string("/", "split_source"), "manifest");
  EXPECT_EQ(f.attr_int("/maps/16", "displacement_from_normals"), 0);
  // No M in the scan set: estimated by ICA, parameters stored.
  EXPECT_EQ(f.shape("/maps/16/M"), (Shape{6, 16, 16, 3}));
  EXPECT_EQ(f.shape("/normalisation/16/ica/melanin_density"), (Shape{3}));
  EXPECT_GT(f.attr_int("/normalisation/16/ica", "pixels"), 0);
}

TEST_F(PrepareTest, SeededSplitIsDeterministicWithAtLeastOneTestSubject) {
  EXPECT_EQ(seeded_split(10, 0.1, 3), seeded_split(10, 0.1, 3));
  EXPECT_NE(seeded_split(40, 0.1, 3), seeded_split(40, 0.1, 4));
  for (int64_t n : {2, 5, 9, 100}) {
    auto s = seeded_split(n, 0.1, 1);
    int64_t t = 0;
    for (auto v : s) t += v;
    EXPECT_EQ(t, std::max<int64_t>(1, std::llround(0.1 * n))) << n;
  }
  EXPECT_EQ(seeded_split(1, 0.5, 0), (std::vector<uint8_t>{0}));
  EXPECT_EQ(seeded_split(4, 0.0, 0), (std::vector<uint8_t>{0, 0, 0, 0}));
}

TEST_F(PrepareTest, KabschRecoversARigidMotion) {
  const auto q = test::tiny_template(5).mesh.positions;
  const double a = 0.7, c = std::cos(a), s = std::sin(a);
  std::vector<std::array<float, 3>> p;
  for (const auto& v : q)  // p = R^T (q - t)
    p.push_back({static_cast<float>(c * (v[0] - 1) + s * (v[1] + 2)), static_cast<float>(-s * (v[0] - 1) + c * (v[1] + 2)),
                 static_cast<float>(v[2] - 3)});
  const geometry::RigidTransform T = geometry::kabsch(p, q);
  for (size_t i = 0; i < q.size(); ++i) {
    const auto b = T.apply(p[i]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(b[k], q[i][k], 1e-4);
  }
}

// Each validation problem alone: prepare fails naming it and writes nothing.
TEST_F(PrepareTest, EachValidationProblemAloneWritesNothing) {
  struct Case {
    const char* name;
    std::function<void(PrepareTest&)> damage;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {"missing file", [](PrepareTest& t) { fs::remove(t.scans() / "subjects/s1002/S.png"); },
       {"subject s1002", "maps.S", "does not exist"}},
      {"topology",
       [](PrepareTest& t) {
         io::TriMesh m = test::tiny_template(5).mesh;
         io::write_obj(t.scans() / "subjects/s1001/mesh.obj", m);
       },
       {"subject s1001", "does not match the template's topology"}},
      {"aspect ratio",
       [](PrepareTest& t) {
         io::write_image(t.scans() / "subjects/s1003/C.png", Tensor::full({3, 16, 32}, 0.5),
                         {.tensor = io::ColorEncoding::srgb, .file = io::ColorEncoding::srgb});
       },
       {"subject s1003", "maps.C", "32x16", "square"}},
      {"channels",
       [](PrepareTest& t) { io::write_image(t.scans() / "subjects/s1004/N.png", Tensor::full({1, 32, 32}, 0.5)); },
       {"subject s1004", "maps.N", "1 channels, expected 3"}},
      {"NaN in a mesh",
       [](PrepareTest& t) {
         io::TriMesh m = t.set_.tmpl.mesh;
         m.positions[4][1] = std::nanf("");
         // A binary PLY holds the NaN as is (OpenMesh skips an OBJ's `v nan` line, which is a different error).
         io::write_ply(t.scans() / "subjects/s1005/mesh.ply", m);
         t.edit_manifest("subjects/s1005/mesh.obj", "subjects/s1005/mesh.ply");
       },
       {"subject s1005", "1 vertices have NaN"}},
      {"NaN in an EXR map",
       [](PrepareTest& t) {
         Tensor d = Tensor::full({1, 32, 32}, 0.1);
         d.data<float>()[7] = std::nanf("");
         io::write_image(t.scans() / "subjects/s1000/disp.exr", d);
         t.edit_manifest("maps: {C: subjects/s1000/C.png,", "maps: {displacement: subjects/s1000/disp.exr, C: subjects/s1000/C.png,");
       },
       {"subject s1000", "displacement", "1 values are NaN"}},
      {"duplicate id", [](PrepareTest& t) { t.edit_manifest("id: s1004", "id: s1001"); }, {"duplicate id 's1001'"}},
      {"unknown class", [](PrepareTest& t) { t.edit_manifest("age: old", "age: ancient"); }, {"unknown class 'ancient'"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    make();
    c.damage(*this);
    try {
      prepare_dataset(scans(), out(), small());
      ADD_FAILURE() << "prepare accepted a scan set with a problem: " << c.name;
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("1 problem,"), std::string::npos) << msg;
      for (const auto& part : c.expect) EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
    }
    expect_nothing_written();
    const ScanSetCheck chk = check_scan_set(scans());
    EXPECT_EQ(chk.problems.size(), 1u) << chk.summary();
  }
}

TEST_F(PrepareTest, SeveralProblemsAreAllListed) {
  make();
  fs::remove(scans() / "subjects/s1002/S.png");
  io::write_image(scans() / "subjects/s1004/N.png", Tensor::full({1, 32, 32}, 0.5));
  io::write_obj(scans() / "subjects/s1001/mesh.obj", test::tiny_template(5).mesh);
  edit_manifest("age: old", "age: ancient");
  edit_manifest("id: s1003", "id: s1000");
  try {
    prepare_dataset(scans(), out(), small());
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const char* part : {"5 problems, nothing written", "s1002: maps.S", "s1004: maps.N", "s1001: mesh",
                             "unknown class 'ancient'", "duplicate id 's1000'"})
      EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
  }
  expect_nothing_written();
}

TEST_F(PrepareTest, RefusesBadOptions) {
  make();
  PrepareOptions o = small();
  o.resolutions = {16, 16};
  test::expect_error([&] { prepare_dataset(scans(), out(), o); }, {"--res 16", "twice"});
  o = small();
  o.test_fraction = 1.0;
  test::expect_error([&] { prepare_dataset(scans(), out(), o); }, {"--test-fraction"});
  test::expect_error([&] { prepare_dataset(scans(), dir_ / "nowhere" / "x.h5", small()); }, {"does not exist"});
  expect_nothing_written();
}

}  // namespace
}  // namespace hf::data

namespace hf::data {
namespace {

// The real scan's maps (Lee Perry-Smith, CC BY 3.0, ../shared) as one subject on the grid template: JPEG maps of
// 4096^2 (or whatever is staged) read, resampled to 64^2, A, H, M by ICA and the given displacement all finite.
TEST_F(PrepareTest, RealScanMapsPrepare) {
  HF_REQUIRE_SHARED(shared);
  const fs::path lps = shared / "data" / "lee-perry-smith";
  if (!fs::exists(lps / "Map-COL.jpg")) GTEST_SKIP() << lps << " not staged";
  test::TinyScanSetOptions so;
  so.subjects = 1;
  make(so);
  ScanSet s = read_scan_set(scans());
  s.attribution = "Infinite, 3D Head Scan by Lee Perry-Smith is licensed under a Creative Commons Attribution 3.0 Unported License.";
  auto& m = s.subjects[0].maps;
  m["C"] = fs::absolute(lps / "Map-COL.jpg");
  m["S"] = fs::absolute(lps / "Map-SPEC.jpg");
  m["N"] = fs::absolute(lps / "Infinite-Level_02_Tangent_SmoothUV.jpg");
  write_manifest(scans(), s);
  PrepareOptions o;
  o.resolutions = {64};
  prepare_dataset(scans(), out(), o);
  const io::H5File f = io::H5File::open(out());
  EXPECT_EQ(f.attr_string("/", "attribution"), s.attribution);
  for (const char* name : {"C", "A", "H", "M", "S", "N", "displacement"})
    for (float v : f.read(std::string("/maps/64/") + name).to_vector<float>()) ASSERT_TRUE(std::isfinite(v)) << name;
  EXPECT_EQ(f.attr_int("/maps/64", "displacement_from_normals"), 1);
  // One subject: the PCA keeps no component and A is the mean, i.e. C itself.
  EXPECT_EQ(f.shape("/pca/64/components")[0], 0);
  auto C = f.read("/maps/64/C").to_vector<float>(), A = f.read("/maps/64/A").to_vector<float>();
  for (size_t i = 0; i < C.size(); ++i) ASSERT_NEAR(C[i], A[i], 1e-6);
}

}  // namespace
}  // namespace hf::data
