// Scan-set folders: manifest and template round trip, every manifest problem listed at once, .npy files.
#include "datasets/scan_set/scan_set.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"
#include "tests/support/tiny_scan_set.h"

namespace hf::data {
namespace {

namespace fs = std::filesystem;
using test::TempDirTest;

class ScanSetTest : public TempDirTest {
 protected:
  std::string manifest() const {
    std::ifstream is(dir_ / "manifest.yaml");
    std::stringstream ss;
    ss << is.rdbuf();
    return ss.str();
  }
  void set_manifest(const std::string& text) const { std::ofstream(dir_ / "manifest.yaml") << text; }
  // Replaces the first occurrence of `from` in the manifest.
  void edit(const std::string& from, const std::string& to) const {
    std::string m = manifest();
    const size_t pos = m.find(from);
    ASSERT_NE(pos, std::string::npos) << "'" << from << "' not in the manifest:\n" << m;
    m.replace(pos, from.size(), to);
    set_manifest(m);
  }
  static std::string all(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += x + "\n";
    return s;
  }
};

TEST_F(ScanSetTest, RoundTripKeepsEverything) {
  test::TinyScanSetOptions opt;
  opt.with_alpha = opt.with_splits = opt.with_M = true;
  const ScanSet w = test::write_tiny_scan_set(dir_, opt);
  std::vector<std::string> problems;
  const ScanSet r = read_scan_set(dir_, &problems);
  EXPECT_TRUE(problems.empty()) << all(problems);
  EXPECT_EQ(r.name, "tiny");
  EXPECT_EQ(r.units, "cm");
  EXPECT_TRUE(r.synthetic);
  EXPECT_EQ(r.attribution, w.attribution);
  EXPECT_EQ(r.classes, w.classes);
  EXPECT_EQ(r.alphas, w.alphas);
  ASSERT_EQ(r.subjects.size(), w.subjects.size());
  for (size_t i = 0; i < r.subjects.size(); ++i) {
    EXPECT_EQ(r.subjects[i].id, w.subjects[i].id);
    EXPECT_EQ(r.subjects[i].labels, w.subjects[i].labels);
    EXPECT_EQ(r.subjects[i].split, w.subjects[i].split);
    EXPECT_EQ(r.subjects[i].mesh, w.subjects[i].mesh);
    EXPECT_EQ(r.subjects[i].maps, w.subjects[i].maps);
    EXPECT_EQ(r.subjects[i].C_alpha, w.subjects[i].C_alpha);
  }
  EXPECT_EQ(r.tmpl.name, w.tmpl.name);
  EXPECT_EQ(template_hash(r.tmpl), template_hash(w.tmpl));
  EXPECT_EQ(r.tmpl.vertex_part, w.tmpl.vertex_part);
  EXPECT_EQ(r.tmpl.landmarks, w.tmpl.landmarks);
  EXPECT_EQ(r.tmpl.mesh.positions, w.tmpl.mesh.positions);
  ASSERT_TRUE(r.tmpl.masks.defined());
  EXPECT_EQ(r.tmpl.masks.to_vector<uint8_t>(), w.tmpl.masks.to_vector<uint8_t>());
  EXPECT_NO_THROW(validate_template(r.tmpl));
  // Writing what was read gives the same manifest text.
  const std::string before = manifest();
  write_manifest(dir_, r);
  EXPECT_EQ(manifest(), before);
}

// Numbers and booleans read with the configs' parser (framework/core/scalar_parse.h): every spelling of either.
TEST_F(ScanSetTest, ScalarsSpelledAsInConfigs) {
  test::write_tiny_scan_set(dir_, {});
  const std::string original = manifest();
  for (const auto& [spelling, value] : std::vector<std::pair<std::string, bool>>{
           {"true", true}, {"True", true}, {"TRUE", true}, {"yes", true},
           {"false", false}, {"False", false}, {"FALSE", false}, {"no", false}}) {
    set_manifest(original);
    edit("synthetic: true", "synthetic: " + spelling);
    edit("version: 1", "version: +1");
    std::vector<std::string> problems;
    const ScanSet r = read_scan_set(dir_, &problems);
    EXPECT_TRUE(problems.empty()) << spelling << "\n" << all(problems);
    EXPECT_EQ(r.synthetic, value) << spelling;
  }
}

TEST_F(ScanSetTest, IdentityBasisTravels) {
  test::write_tiny_scan_set(dir_);
  ScanSet s = read_scan_set(dir_);
  Generator g(3);
  s.tmpl.identity_basis = Tensor::randn({2, s.tmpl.num_vertices(), 3}, g);
  write_template_files(dir_, s);
  write_manifest(dir_, s);
  const ScanSet r = read_scan_set(dir_);
  ASSERT_TRUE(r.tmpl.identity_basis.defined());
  EXPECT_EQ(r.tmpl.identity_basis.to_vector<float>(), s.tmpl.identity_basis.to_vector<float>());
  EXPECT_EQ(r.template_files.identity_basis, fs::path("template/identity_basis.npy"));
}

TEST_F(ScanSetTest, EveryProblemListedAtOnce) {
  test::write_tiny_scan_set(dir_);
  edit("gender: female", "gender: unknown_gender");       // unknown class name
  edit("id: s1002", "id: s1001");                           // duplicate id
  edit("mesh: subjects/s1003/mesh.obj", "split: sometimes\n    mesh: subjects/s1003/mesh.obj");  // bad split
  edit("  age: [young, adult, old]\n", "");                 // labels.age of every subject now undeclared
  edit("maps: {C: subjects/s1004/C.png, ", "maps: {");      // missing required map C
  edit("format: headforge-scan-set", "format: something-else");
  fs::remove(dir_ / "template" / "mask_lips.png");          // missing template file
  // A part-label file with one unknown name and one line too few.
  {
    std::ifstream is(dir_ / "template" / "parts.txt");
    std::string line, out;
    int n = 0;
    while (std::getline(is, line)) {
      if (n == 0) line = "shoulder";
      if (n++ < 35) out += line + "\n";
    }
    std::ofstream(dir_ / "template" / "parts.txt") << out;
  }
  // A mask of another size.
  {
    Tensor m = Tensor::ones({1, 8, 8});
    io::write_image(dir_ / "template" / "mask_eyes.png", m, {.format = io::PixelFormat::uint8});
  }
  std::vector<std::string> problems;
  read_scan_set(dir_, &problems);
  const std::string text = all(problems);
  for (const char* want : {"unknown class 'unknown_gender'", "duplicate id 's1001'", "split 'sometimes'",
                           "label 'age' is not declared", "missing key 'maps.C'", "format is 'something-else'",
                           "mask_lips.png does not exist", "unknown part names: 'shoulder'", "35 part labels for the mesh's 36",
                           "mask_eyes.png is 8x8"})
    EXPECT_NE(text.find(want), std::string::npos) << "missing '" << want << "' in:\n" << text;
  for (const auto& p : problems) EXPECT_NE(p.find("manifest.yaml"), std::string::npos) << p;
  // Without a list, the first problem throws.
  test::expect_error([&] { read_scan_set(dir_); }, {"manifest.yaml", "format is 'something-else'"});
}

TEST_F(ScanSetTest, ANameTheSystemCannotLookUpIsAProblemNotAThrow) {
  // fuzz_manifest: a 300-byte file name (the limit is 255) made std::filesystem::exists throw; it ended the program.
  test::write_tiny_scan_set(dir_);
  edit("mesh: template/mesh.obj", "mesh: template/" + std::string(300, 'x') + ".obj");
  edit("parts: template/parts.txt", "parts: template/" + std::string(300, 'y') + ".txt");
  std::vector<std::string> problems;
  EXPECT_NO_THROW(read_scan_set(dir_, &problems));
  const std::string text = all(problems);
  for (const char* want : {"template.mesh: file ", "template.parts: file ", "cannot be looked up (File name too long)"})
    EXPECT_NE(text.find(want), std::string::npos) << "missing '" << want << "' in:\n" << text;
  test::expect_error([&] { read_scan_set(dir_); }, {"manifest.yaml", "template.mesh", "cannot be looked up"});
}

TEST_F(ScanSetTest, MissingKeysAreNamed) {
  set_manifest("format: headforge-scan-set\nsubjects:\n  - id: a\n");
  std::vector<std::string> problems;
  read_scan_set(dir_, &problems);
  const std::string text = all(problems);
  for (const char* want : {"missing key 'version'", "missing key 'template'", "subjects[0] (a).mesh", "missing key 'maps'"})
    EXPECT_NE(text.find(want), std::string::npos) << "missing '" << want << "' in:\n" << text;
}

TEST_F(ScanSetTest, NoManifestOrBadYaml) {
  test::expect_error([&] { read_scan_set(dir_); }, {"no manifest.yaml"});
  set_manifest("subjects: [unclosed\n");
  test::expect_error([&] { read_scan_set(dir_); }, {"manifest.yaml", "not valid YAML"});
}

TEST_F(ScanSetTest, AlphaFamilyMustMatchTheDeclaredAlphas) {
  test::TinyScanSetOptions opt;
  opt.with_alpha = true;
  test::write_tiny_scan_set(dir_, opt);
  edit("alphas: [0.5, 2]", "alphas: [0.5, 2, 3]");
  std::vector<std::string> problems;
  read_scan_set(dir_, &problems);
  EXPECT_EQ(problems.size(), 6u);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("C_alpha has alphas [0.5, 2]"), std::string::npos) << problems[0];
}

TEST_F(ScanSetTest, NpyRoundTripAndRefusals) {
  Generator g(1);
  const Tensor t = Tensor::randn({3, 5, 2}, g);
  write_npy_f32(dir_ / "a.npy", t);
  const Tensor r = read_npy_f32(dir_ / "a.npy");
  EXPECT_EQ(r.shape(), t.shape());
  EXPECT_EQ(r.to_vector<float>(), t.to_vector<float>());
  // Header padded so the data starts on a 64-byte boundary, as NumPy writes it.
  EXPECT_EQ((fs::file_size(dir_ / "a.npy") - 30 * 4) % 64, 0u);
  const Tensor v = Tensor::from_vector<float>({1, 2, 3}, {3});
  write_npy_f32(dir_ / "v.npy", v);
  EXPECT_EQ(read_npy_f32(dir_ / "v.npy").to_vector<float>(), v.to_vector<float>());
  // A float64 array (as NumPy writes it by default) is refused by name.
  std::string h = "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), }";
  h.append((64 - (10 + h.size() + 1) % 64) % 64, ' ');
  h += '\n';
  std::ofstream(dir_ / "d.npy", std::ios::binary) << std::string("\x93NUMPY\x01\x00", 8) << static_cast<char>(h.size())
                                                  << '\0' << h << std::string(8, '\0');
  test::expect_error([&] { read_npy_f32(dir_ / "d.npy"); }, {"d.npy", "'<f8'"});
  std::ofstream(dir_ / "x.npy") << "hello";
  test::expect_error([&] { read_npy_f32(dir_ / "x.npy"); }, {"x.npy", "not a NumPy"});
}

TEST_F(ScanSetTest, RealIctBasisReads) {
  HF_REQUIRE_SHARED(shared);
  const fs::path f = shared / "data" / "ict-facekit" / "identity_offsets_head_f32.npy";
  if (!fs::exists(f)) GTEST_SKIP() << f << " not staged";
  const Tensor b = read_npy_f32(f);
  EXPECT_EQ(b.shape(), (Shape{100, 11248, 3}));
}

}  // namespace
}  // namespace hf::data
