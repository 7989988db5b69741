// The bad-input corpus (issue 17): each case spoils one input of a real verb and runs build/headforge on it. Every
// case must exit as the README's exit-code table says (1 for bad input, 2 for a usage error), never by a signal,
// with one `headforge: error:` message naming the file (or key, or option) and what was expected, and leave the
// folder exactly as it was (no output file or folder, no temp file).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "framework/io/hdf5/h5_seal.h"
#include "framework/io/image/image.h"
#include "framework/io/mesh/mesh.h"
#include "tests/support/cli_run.h"
#include "tests/support/source_root.h"
#include "tests/support/tiny_scan_set.h"

namespace hf {
namespace {

namespace fs = std::filesystem;
using test::run_headforge;

const fs::path kRoot = test::source_root();

// The inputs a case starts from, made on demand in `dir/in` and then spoilt by the case.
class Inputs {
 public:
  explicit Inputs(fs::path dir) : dir_(std::move(dir)) {}
  const fs::path& dir() const { return dir_; }

  // A valid three-subject scan set (tiny grid template, 32² maps): in/ss.
  fs::path scan_set() {
    const fs::path ss = dir_ / "in/ss";
    if (!fs::exists(ss)) test::write_tiny_scan_set(ss, {.subjects = 3});
    return ss;
  }
  // That scan set prepared at 16²: in/d.h5.
  fs::path dataset() {
    const fs::path d = dir_ / "in/d.h5";
    if (!fs::exists(d)) run_ok("prepare --scans " + scan_set().string() + " --out " + d.string() + " --res 16 --quiet");
    return d;
  }
  // A finished 4-step regression run (checkpoints at steps 2 and 4): in/run; returns its latest checkpoint.
  fs::path checkpoint() {
    const fs::path run = dir_ / "in/run";
    if (!fs::exists(run)) run_ok("train " + regression() + " " + kSmallRun + " --out " + run.string());
    return run / "checkpoints/ckpt-4.h5";
  }
  // The import inputs of a 10-unit quad: in/quad.obj, in/C.png, in/S.png, in/N.png.
  void import_inputs() {
    fs::create_directories(dir_ / "in");
    write("in/quad.obj", "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\n"
                         "f 1/1 3/3 4/4\n");
    io::write_image(dir_ / "in/C.png", Tensor::full({3, 16, 16}, 0.5f),
                    {.tensor = io::ColorEncoding::srgb, .file = io::ColorEncoding::srgb});
    io::write_image(dir_ / "in/S.png", Tensor::full({1, 16, 16}, 0.25f));
    io::write_image(dir_ / "in/N.png", Tensor::full({3, 16, 16}, 0.5f));
  }
  // `import` of the quad with `map` replaced by `file` (or the mesh, for map "mesh"), into out/.
  std::string import_with(const std::string& map, const std::string& file) {
    import_inputs();
    std::map<std::string, std::string> a = {{"mesh", "in/quad.obj"}, {"C", "in/C.png"}, {"S", "in/S.png"},
                                            {"N", "in/N.png"}};
    a[map] = file;
    return "import --mesh " + a["mesh"] + " --C " + a["C"] + " --S " + a["S"] + " --N " + a["N"] +
           " --scale 3.5 --out out";
  }

  void write(const std::string& rel, const std::string& text) {
    fs::create_directories((dir_ / rel).parent_path());
    std::ofstream(dir_ / rel, std::ios::binary) << text;
  }
  std::string read(const fs::path& file) const { return test::slurp(file); }
  // Replaces the first `from` in `file` by `to` (the case fails if `from` is absent).
  void edit(const fs::path& file, const std::string& from, const std::string& to) {
    std::string s = read(file);
    const size_t at = s.find(from);
    ASSERT_NE(at, std::string::npos) << from << " not in " << file;
    s.replace(at, from.size(), to);
    std::ofstream(file, std::ios::binary) << s;
  }
  // Keeps the first `keep` (a fraction) of `file`'s bytes.
  void truncate(const fs::path& file, double keep) {
    const std::string s = read(file);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << s.substr(0, static_cast<size_t>(s.size() * keep));
  }
  // A 256² RGB noise image at `rel` in the format of its extension (noise: a truncation cuts into pixel data).
  void noise_image(const std::string& rel, OIIO::TypeDesc type = OIIO::TypeDesc::UINT8) {
    const int R = 256;
    std::vector<float> px(R * R * 3);
    uint32_t x = 12345;
    for (float& v : px) v = static_cast<float>((x = x * 1664525u + 1013904223u) >> 8) / 16777216.0f;
    fs::create_directories((dir_ / rel).parent_path());
    auto out = OIIO::ImageOutput::create((dir_ / rel).string());
    ASSERT_TRUE(out && out->open((dir_ / rel).string(), OIIO::ImageSpec(R, R, 3, type)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
    out->close();
  }
  // Removes `object` (a group or dataset) from an HDF5 file (and seals it again, so the reader's own check speaks).
  static void h5_delete(const fs::path& file, const std::string& object) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0) << file;
    EXPECT_GE(H5Ldelete(f, object.c_str(), H5P_DEFAULT), 0) << object;
    H5Fclose(f);
    io::seal_hdf5_file(file);
  }
  // Flips the bits of the byte at `at` (a fraction of the file's length).
  void flip_byte(const fs::path& file, double at) {
    std::string s = read(file);
    s[static_cast<size_t>(static_cast<double>(s.size()) * at)] ^= static_cast<char>(0xff);
    std::ofstream(file, std::ios::binary | std::ios::trunc) << s;
  }
  // Rewrites a string or int64 attribute of the root of an HDF5 file (sealed again afterwards).
  static void h5_set_root_attr(const fs::path& file, const std::string& name, const std::string& value) {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0) << file;
    H5Adelete(f, name.c_str());
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size());
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(a, type, value.data()), 0);
    H5Aclose(a), H5Sclose(space), H5Tclose(type), H5Fclose(f);
    io::seal_hdf5_file(file);
  }
  static void h5_set_root_attr(const fs::path& file, const std::string& name, int64_t value) {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0) << file;
    H5Adelete(f, name.c_str());
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = H5Acreate2(f, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(a, H5T_NATIVE_INT64, &value), 0);
    H5Aclose(a), H5Sclose(space), H5Fclose(f);
    io::seal_hdf5_file(file);
  }

  static std::string regression() { return (kRoot / "configs/small/regression.yaml").string(); }
  static constexpr const char* kSmallRun =
      "train.steps=4 train.batch=8 train.checkpoint_every=2 'model.sizes=[2,4,1]' --quiet";

 private:
  void run_ok(const std::string& args) {
    const auto r = run_headforge(args, dir_);
    ASSERT_EQ(r.code, 0) << args << "\n" << r.err;
  }
  fs::path dir_;
};

// A PNG whose header declares width x height (8-bit RGB) followed by one tiny IDAT: only the header is plausible.
std::string png_header(uint32_t width, uint32_t height) {
  auto crc = [](const std::string& bytes) {
    uint32_t c = 0xffffffffu;
    for (unsigned char b : bytes) {
      c ^= b;
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return c ^ 0xffffffffu;
  };
  auto be32 = [](uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; };
  auto chunk = [&](const std::string& type, const std::string& data) {
    return be32(static_cast<uint32_t>(data.size())) + type + data + be32(crc(type + data));
  };
  const std::string ihdr = be32(width) + be32(height) + std::string{8, 2, 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8)) +
         chunk("IEND", "");
}

struct Case {
  std::string name;  // the test's name
  std::function<std::string(Inputs&)> make;  // spoils an input and returns the verb's arguments
  int code;                                  // 1 bad input, 2 usage error
  std::vector<std::string> expect;           // in the message: the file (or key or option) and what was expected
};

// Every file under `dir` with its bytes, except log.txt files (a failed resume logs the error in the run's log).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (e.is_directory()) files[rel + "/"] = "";
    else if (e.path().filename() != "log.txt") files[rel] = test::slurp(e.path());
  }
  return files;
}

std::string config_case(Inputs& in, const std::string& yaml, const std::string& extra = "") {
  in.write("in/x.yaml", yaml);
  return "train in/x.yaml --out out --quiet" + extra;
}
const char* kGoodConfig = "defaults: [BASE]\nstage: regression\nmodel:\n  type: mlp\n  sizes: [2, 4, 1]\noptim:\n  type: adam\n";
std::string good_config(const std::string& replace_from = "", const std::string& replace_to = "") {
  std::string s = kGoodConfig;
  s.replace(s.find("BASE"), 4, (kRoot / "configs/small/base.yaml").string());
  if (!replace_from.empty()) s.replace(s.find(replace_from), replace_from.size(), replace_to);
  return s;
}
// prepare of the (spoilt) scan set into out.h5.
std::string prepare_args(Inputs& in) { return "prepare --scans " + in.scan_set().string() + " --out out.h5 --res 16 --quiet"; }
fs::path subject(Inputs& in, const std::string& file) { return in.scan_set() / "subjects/s1000" / file; }
// train --resume with the regression config on the run whose checkpoint the case spoilt.
std::string resume_args(const fs::path& ckpt) {
  return "train " + Inputs::regression() + " " + Inputs::kSmallRun + " train.steps=6 --out in/run --resume " + ckpt.string();
}

std::vector<Case> corpus() {
  std::vector<Case> c;
  // --- configs: types, ranges, keys, syntax, includes, overrides
  c.push_back({"ConfigWrongType", [](Inputs& in) { return config_case(in, good_config() + "train: {steps: abc, batch: 4}\n"); },
               1, {"in/x.yaml:", "train.steps", "expected an integer", "abc"}});
  c.push_back({"ConfigOutOfRange", [](Inputs& in) { return config_case(in, good_config() + "train: {steps: 0, batch: 4}\n"); },
               1, {"in/x.yaml:", "train.steps", ">= 1"}});
  c.push_back({"ConfigNegativeSeed", [](Inputs& in) { return config_case(in, good_config() + "run: {seed: -3}\n"); },
               1, {"in/x.yaml:", "run.seed", ">= 0"}});
  c.push_back({"ConfigUnknownKey", [](Inputs& in) { return config_case(in, good_config() + "train: {stepz: 3}\n"); },
               1, {"in/x.yaml:", "train.stepz", "unknown key"}});
  c.push_back({"ConfigMissingRequiredStage",
               [](Inputs& in) { return config_case(in, good_config("stage: regression\n", "")); }, 1, {"in/x.yaml", "stage"}});
  c.push_back({"ConfigUnknownStage",
               [](Inputs& in) { return config_case(in, good_config("stage: regression", "stage: nope")); }, 1,
               {"in/x.yaml:", "stage", "nope", "regression"}});
  c.push_back({"ConfigBadEnum",
               [](Inputs& in) { return config_case(in, good_config("type: mlp\n", "type: mlp\n  activation: sigmoid\n")); },
               1, {"in/x.yaml:", "model.activation", "sigmoid", "tanh"}});
  c.push_back({"ConfigBadListElement",
               [](Inputs& in) { return config_case(in, good_config("[2, 4, 1]", "[2, a, 1]")); }, 1,
               {"in/x.yaml:", "model.sizes", "integer"}});
  c.push_back({"ConfigNonFiniteNumber",
               [](Inputs& in) { return config_case(in, good_config("type: adam\n", "type: adam\n  lr: .nan\n")); }, 1,
               {"in/x.yaml:", "optim.lr", ".nan"}});
  c.push_back({"ConfigYamlSyntax", [](Inputs& in) { return config_case(in, good_config() + "train: [1, 2\n"); }, 1,
               {"in/x.yaml:", "YAML"}});
  c.push_back({"ConfigDuplicateKey", [](Inputs& in) { return config_case(in, good_config() + "stage: regression\n"); },
               1, {"in/x.yaml:", "stage", "duplicate"}});
  c.push_back({"ConfigMissingInclude",
               [](Inputs& in) { return config_case(in, good_config((kRoot / "configs/small/base.yaml").string(), "gone.yaml")); },
               1, {"in/x.yaml:", "gone.yaml"}});
  c.push_back({"ConfigIncludeCycle",
               [](Inputs& in) {
                 in.write("in/y.yaml", "defaults: [x.yaml]\n");
                 return config_case(in, good_config((kRoot / "configs/small/base.yaml").string(), "y.yaml"));
               },
               1, {"x.yaml", "y.yaml", "cycle"}});
  c.push_back({"ConfigNotAMapping", [](Inputs& in) { return config_case(in, "- just\n- a list\n"); }, 1, {"in/x.yaml"}});
  c.push_back({"ConfigEmptyFile", [](Inputs& in) { return config_case(in, ""); }, 1, {"in/x.yaml"}});
  c.push_back({"ConfigBinaryGarbage", [](Inputs& in) { return config_case(in, std::string("\x00\xff\xfe\x01{[", 6)); }, 1,
               {"in/x.yaml"}});
  c.push_back({"ConfigMissingFile", [](Inputs& in) { return std::string("train in/none.yaml --out out"); }, 1,
               {"in/none.yaml"}});
  c.push_back({"OverrideWrongType",
               [](Inputs& in) { return config_case(in, good_config() + "train: {steps: 3, batch: 4}\n", " train.steps=abc"); },
               1, {"train.steps=abc", "expected an integer"}});
  c.push_back({"OverrideUnknownKey",
               [](Inputs& in) { return config_case(in, good_config() + "train: {steps: 3, batch: 4}\n", " train.nokey=1"); },
               1, {"train.nokey", "unknown key"}});
  c.push_back({"OverrideOutOfRange",
               [](Inputs& in) { return config_case(in, good_config() + "train: {steps: 3, batch: 4}\n", " train.batch=0"); },
               1, {"train.batch", ">= 1"}});
  c.push_back({"OverrideWithoutEquals",
               [](Inputs& in) { return config_case(in, good_config() + "train: {steps: 3, batch: 4}\n", " train.steps"); },
               1, {"train.steps", "KEY=VALUE"}});
  // --- usage errors
  c.push_back({"UsageUnknownVerb", [](Inputs&) { return std::string("trian x.yaml"); }, 2, {"unknown verb 'trian'", "train"}});
  c.push_back({"UsageUnknownOption", [](Inputs&) { return "train " + Inputs::regression() + " --bogus"; }, 2, {"--bogus"}});
  c.push_back({"UsageMissingArgument", [](Inputs&) { return std::string("prepare --out out.h5"); }, 2, {"--scans"}});
  c.push_back({"UsageBadNumber", [](Inputs&) { return std::string("synth --out out --subjects many"); }, 2,
               {"--subjects", "many"}});

  // --- scan-set manifests
  c.push_back({"ManifestMissing",
               [](Inputs& in) { fs::remove(in.scan_set() / "manifest.yaml"); return prepare_args(in); }, 1,
               {"in/ss", "manifest.yaml"}});
  c.push_back({"ManifestNotYaml",
               [](Inputs& in) { in.write("in/ss/manifest.yaml", "format: [headforge-scan-set\n"); return prepare_args(in); },
               1, {"in/ss", "not valid YAML"}});
  c.push_back({"ManifestWrongFormat",
               [](Inputs& in) { in.edit(in.scan_set() / "manifest.yaml", "headforge-scan-set", "other-set"); return prepare_args(in); },
               1, {"in/ss", "format", "headforge-scan-set"}});
  c.push_back({"ManifestNewerVersion",
               [](Inputs& in) { in.edit(in.scan_set() / "manifest.yaml", "version: 1", "version: 7"); return prepare_args(in); },
               1, {"in/ss", "version", "7"}});
  c.push_back({"ManifestUnknownClass",
               [](Inputs& in) { in.edit(in.scan_set() / "manifest.yaml", "age: young", "age: ancient"); return prepare_args(in); },
               1, {"in/ss", "unknown class 'ancient'"}});
  c.push_back({"ManifestDuplicateSubject",
               [](Inputs& in) { in.edit(in.scan_set() / "manifest.yaml", "id: s1001", "id: s1000"); return prepare_args(in); },
               1, {"in/ss", "duplicate id 's1000'"}});
  c.push_back({"ManifestMissingRequiredMap",
               [](Inputs& in) { in.edit(in.scan_set() / "manifest.yaml", "C: subjects/s1000/C.png, ", ""); return prepare_args(in); },
               1, {"in/ss", "s1000", "maps.C"}});
  c.push_back({"ManifestMapFileMissing",
               [](Inputs& in) { fs::remove(subject(in, "S.png")); return prepare_args(in); }, 1,
               {"s1000/S.png", "does not exist"}});

  // --- meshes
  c.push_back({"MeshWrongTopology",
               [](Inputs& in) {
                 const fs::path m = subject(in, "mesh.obj");
                 std::string s = in.read(m);
                 s = s.substr(0, s.rfind("\nf ") + 1);  // the last triangle gone
                 in.write(fs::relative(m, in.dir()).string(), s);
                 return prepare_args(in);
               },
               1, {"s1000/mesh.obj", "topology"}});
  c.push_back({"MeshNanCoordinates",  // OBJ text: OpenMesh drops the line, which read_mesh notices
               [](Inputs& in) { in.edit(subject(in, "mesh.obj"), "\nv ", "\nv nan 0 0\n# "); return prepare_args(in); }, 1,
               {"s1000/mesh.obj", "could not parse", "not a finite number"}});
  c.push_back({"MeshNanCoordinatesPly",  // binary PLY: the NaN arrives, and prepare's check names it
               [](Inputs& in) {
                 const fs::path m = subject(in, "mesh.obj");
                 io::TriMesh mesh = io::read_mesh(m);
                 mesh.positions[3][1] = std::nanf("");
                 mesh.uvs.clear(), mesh.face_uvs.clear();
                 io::write_ply(subject(in, "mesh.ply"), mesh);
                 in.edit(in.scan_set() / "manifest.yaml", "s1000/mesh.obj", "s1000/mesh.ply");
                 return prepare_args(in);
               },
               1, {"s1000/mesh.ply", "1 vertices have NaN or infinite coordinates"}});
  c.push_back({"MeshHugeCoordinates",
               [](Inputs& in) { in.edit(subject(in, "mesh.obj"), "\nv ", "\nv 1e30 0 0\n# "); return prepare_args(in); }, 1,
               {"s1000/mesh.obj", "1e+30", "beyond"}});
  c.push_back({"MeshNonManifoldEdge",
               [](Inputs& in) {
                 in.write("in/fan.obj", "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nv 0 -10 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                        "f 1/1 2/2 3/3\nf 1/1 2/2 4/3\nf 1/1 2/2 5/3\n");
                 return in.import_with("mesh", "in/fan.obj");
               },
               1, {"in/fan.obj", "non-manifold"}});
  c.push_back({"MeshFaceIndexOutOfRange",
               [](Inputs& in) {
                 in.write("in/bad.obj", "v 0 0 0\nv 10 0 0\nv 0 10 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 9/3\n");
                 return in.import_with("mesh", "in/bad.obj");
               },
               1, {"in/bad.obj"}});
  c.push_back({"MeshMissingUvs",
               [](Inputs& in) {
                 in.write("in/bare.obj", "v 0 0 0\nv 20 0 0\nv 0 20 0\nv 0 0 20\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
                 return in.import_with("mesh", "in/bare.obj");
               },
               1, {"in/bare.obj", "no UVs"}});
  c.push_back({"MeshNoFaces",
               [](Inputs& in) { in.write("in/dots.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"); return in.import_with("mesh", "in/dots.obj"); },
               1, {"in/dots.obj", "faces"}});
  c.push_back({"MeshGarbage",
               [](Inputs& in) { in.write("in/junk.ply", std::string("ply\n\x01\x02garbage\xff", 14)); return in.import_with("mesh", "in/junk.ply"); },
               1, {"in/junk.ply"}});
  c.push_back({"MeshUnsupportedExtension",
               [](Inputs& in) { in.write("in/head.stl", "solid x\n"); return in.import_with("mesh", "in/head.stl"); }, 1,
               {"in/head.stl", ".obj or .ply"}});
  c.push_back({"TemplateMeshMissingUvs",
               [](Inputs& in) {
                 const fs::path m = in.scan_set() / "template/mesh.obj";
                 std::string s = in.read(m), out;
                 std::istringstream lines(s);
                 for (std::string l; std::getline(lines, l);) {
                   if (l.rfind("vt ", 0) == 0) continue;
                   if (l.rfind("f ", 0) == 0)
                     for (size_t p; (p = l.find('/')) != std::string::npos;) l.erase(p, l.find(' ', p) == std::string::npos ? std::string::npos : l.find(' ', p) - p);
                   out += l + "\n";
                 }
                 in.write(fs::relative(m, in.dir()).string(), out);
                 return prepare_args(in);
               },
               1, {"template/mesh.obj", "no UVs"}});

  // --- images
  c.push_back({"ImageTruncatedPng",
               [](Inputs& in) { in.noise_image("in/noise.png"); in.truncate(in.dir() / "in/noise.png", 0.98); return in.import_with("C", "in/noise.png"); },
               1, {"in/noise.png"}});
  c.push_back({"ImageTruncatedJpeg",
               [](Inputs& in) { in.noise_image("in/noise.jpg"); in.truncate(in.dir() / "in/noise.jpg", 0.6); return in.import_with("C", "in/noise.jpg"); },
               1, {"in/noise.jpg", "truncated"}});
  c.push_back({"ImageTruncatedTiff",
               [](Inputs& in) { in.noise_image("in/noise.tif"); in.truncate(in.dir() / "in/noise.tif", 0.6); return in.import_with("C", "in/noise.tif"); },
               1, {"in/noise.tif", "truncated"}});
  c.push_back({"ImageTruncatedExr",
               [](Inputs& in) { in.noise_image("in/noise.exr", OIIO::TypeDesc::HALF); in.truncate(in.dir() / "in/noise.exr", 0.6); return in.import_with("N", "in/noise.exr"); },
               1, {"in/noise.exr"}});
  c.push_back({"ImageTruncatedMapInScanSet",
               [](Inputs& in) {
                 in.noise_image("in/noise.png");
                 in.truncate(in.dir() / "in/noise.png", 0.98);
                 fs::copy_file(in.dir() / "in/noise.png", subject(in, "C.png"), fs::copy_options::overwrite_existing);
                 return prepare_args(in);
               },
               1, {"s1000/C.png"}});
  c.push_back({"ImageHeaderOnly",
               [](Inputs& in) { in.write("in/tiny.png", std::string("\x89PNG\r\n\x1a\n", 8)); return in.import_with("C", "in/tiny.png"); },
               1, {"in/tiny.png"}});
  c.push_back({"ImageWrongChannels",
               [](Inputs& in) { in.import_inputs(); return in.import_with("C", "in/S.png"); }, 1,
               {"in/S.png", "1 channels"}});
  c.push_back({"ImageNonSquare",
               [](Inputs& in) { io::write_image(in.dir() / "in/wide.png", Tensor::zeros({3, 16, 48})); return in.import_with("S", "in/wide.png"); },
               1, {"in/wide.png", "square"}});
  c.push_back({"Image100kPixelSides",
               [](Inputs& in) { in.write("in/huge.png", png_header(100000, 100000)); return in.import_with("C", "in/huge.png"); },
               1, {"in/huge.png", "100000x100000", "at most 16384"}});
  c.push_back({"Image100kPixelSideInScanSet",
               [](Inputs& in) { in.scan_set(); in.write("in/ss/subjects/s1000/N.png", png_header(100000, 8)); return prepare_args(in); },
               1, {"s1000/N.png", "100000x8"}});
  c.push_back({"ImageWrongBitDepth",
               [](Inputs& in) { in.noise_image("in/deep.tif", OIIO::TypeDesc::UINT32); return in.import_with("C", "in/deep.tif"); },
               1, {"in/deep.tif", "uint32", "8- or 16-bit"}});
  c.push_back({"ImageNotAnImage",
               [](Inputs& in) { in.write("in/text.png", "just text, no pixels\n"); return in.import_with("N", "in/text.png"); },
               1, {"in/text.png", "cannot read it as an image"}});

  // --- checkpoints
  c.push_back({"CheckpointOtherModelType",
               [](Inputs& in) { const fs::path k = in.checkpoint(); Inputs::h5_set_root_attr(k, "model_type", "stylegan2"); return resume_args(k); },
               1, {"ckpt-4.h5", "stylegan2", "mlp"}});
  c.push_back({"CheckpointOtherFormatVersion",
               [](Inputs& in) { const fs::path k = in.checkpoint(); Inputs::h5_set_root_attr(k, "format_version", int64_t{2}); return resume_args(k); },
               1, {"ckpt-4.h5", "format version 2"}});
  c.push_back({"CheckpointTruncated",
               [](Inputs& in) { const fs::path k = in.checkpoint(); in.truncate(k, 0.5); return resume_args(k); }, 1,
               {"ckpt-4.h5", "truncated"}});
  c.push_back({"CheckpointByteFlipped",
               [](Inputs& in) { const fs::path k = in.checkpoint(); in.flip_byte(k, 0.6); return resume_args(k); }, 1,
               {"checkpoint ", "ckpt-4.h5 is corrupt: its checksum does not match (truncated or altered)"}});
  // `info` of a fuzz_checkpoint seed (unsealed files, as older checkpoints are), copied to in/AS.
  auto info_of_seed = [](const std::string& seed, const std::string& as) {
    return [seed, as](Inputs& in) {
      fs::create_directories(in.dir() / "in");
      fs::copy_file(kRoot / "fuzz/corpus/checkpoint" / seed, in.dir() / "in" / as);
      return "info in/" + as;
    };
  };
  // The input that makes libhdf5 1.10.8 free an invalid pointer.
  c.push_back({"CheckpointCrashingHdf5", info_of_seed("hdf5_free_in_link_table.h5", "crash.h5"), 1,
               {"checkpoint in/crash.h5 is corrupt (the HDF5 library could not read it: "}});
  // The slow input: the config string declares 4 GiB in a 16 KB file (refused before allocating).
  c.push_back({"CheckpointHugeDeclaredString", info_of_seed("unsealed_config_string_4gib.h5", "huge.h5"), 1,
               {"checkpoint in/huge.h5: dataset 'config' declares 1 element(s) of 4294967010 byte(s), more than a file of"}});
  c.push_back({"CheckpointGarbage",
               [](Inputs& in) { in.write("in/junk.h5", "not an hdf5 file at all"); return "info in/junk.h5"; }, 1,
               {"in/junk.h5"}});
  c.push_back({"CheckpointOtherShapes",
               [](Inputs& in) { return "train " + Inputs::regression() + " " + Inputs::kSmallRun + " 'model.sizes=[2,5,1]' --out out --init " + in.checkpoint().string(); },
               1, {"ckpt-4.h5", "layers.0.weight"}});
  c.push_back({"CheckpointMissingGroup",
               [](Inputs& in) { const fs::path k = in.checkpoint(); Inputs::h5_delete(k, "/optimizers"); return resume_args(k); },
               1, {"ckpt-4.h5", "optimizers"}});
  c.push_back({"CheckpointIsADataset",
               [](Inputs& in) { return "train " + Inputs::regression() + " " + Inputs::kSmallRun + " --out out --init " + in.dataset().string(); },
               1, {"in/d.h5", "not a headforge checkpoint"}});

  // --- prepared datasets
  c.push_back({"DatasetMissingSplit",
               [](Inputs& in) { Inputs::h5_delete(in.dataset(), "/split"); return std::string("info in/d.h5"); }, 1,
               {"in/d.h5", "split"}});
  c.push_back({"DatasetMissingTemplateGroup",
               [](Inputs& in) { Inputs::h5_delete(in.dataset(), "/template"); return std::string("info in/d.h5"); }, 1,
               {"in/d.h5", "template"}});
  c.push_back({"DatasetMissingVertices",
               [](Inputs& in) {
                 Inputs::h5_delete(in.dataset(), "/vertices");
                 return "train " + (kRoot / "configs/small/geometry.yaml").string() + " data=in/d.h5 --out out --quiet";
               },
               1, {"in/d.h5", "vertices"}});
  c.push_back({"DatasetOtherFormatVersion",
               [](Inputs& in) { Inputs::h5_set_root_attr(in.dataset(), "version", int64_t{9}); return std::string("info in/d.h5"); },
               1, {"in/d.h5", "version 9"}});
  c.push_back({"DatasetTruncated",
               [](Inputs& in) {
                 in.truncate(in.dataset(), 0.5);
                 return "train " + (kRoot / "configs/small/geometry.yaml").string() + " data=in/d.h5 --out out --quiet";
               },
               1, {"in/d.h5"}});
  c.push_back({"DatasetByteFlipped",
               [](Inputs& in) {
                 in.flip_byte(in.dataset(), 0.5);
                 return "train " + (kRoot / "configs/small/geometry.yaml").string() + " data=in/d.h5 --out out --quiet";
               },
               1,
               {"in/d.h5 is corrupt: its checksum does not match (truncated or altered)"}});
  c.push_back({"DatasetIsACheckpoint",
               [](Inputs& in) {
                 return "train " + (kRoot / "configs/small/geometry.yaml").string() + " data=" + in.checkpoint().string() +
                        " --out out --quiet";
               },
               1, {"ckpt-4.h5", "dataset"}});
  return c;
}

// Test names carry the case; gtest prints the case's name instead of its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class BadInputs : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hf-bad-input-" + GetParam().name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "in");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_P(BadInputs, ExitsWithOneMessageNamingTheFileAndLeavesNothing) {
  const Case& c = GetParam();
  Inputs in(dir_);
  const std::string args = c.make(in);
  ASSERT_FALSE(HasFatalFailure());
  const auto before = snapshot(dir_);
  const auto r = run_headforge(args, dir_);
  ASSERT_NE(r.code, -1) << "killed by a signal: headforge " << args << "\n" << r.err;
  EXPECT_EQ(r.code, c.code) << "headforge " << args << "\n" << r.err;
  // One message: its first line starts with "headforge: error: "; any further lines are its indented problem list.
  ASSERT_EQ(r.err.rfind("headforge: error: ", 0), 0u) << r.err;
  std::istringstream lines(r.err);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    if (c.code == 1) {
      EXPECT_TRUE(line.rfind("  ", 0) == 0) << "stray line on stderr: " << line << "\n" << r.err;
    }
  }
  EXPECT_EQ(r.err.find("headforge: error:", 1), std::string::npos) << r.err;
  // HF_BAD_INPUTS_LOG=FILE collects every case's message (docs/reliability.md lists them).
  if (const char* log = std::getenv("HF_BAD_INPUTS_LOG"))
    std::ofstream(log, std::ios::app) << c.name << " (exit " << r.code << "): " << r.err;
  for (const std::string& e : c.expect) EXPECT_NE(r.err.find(e), std::string::npos) << "no '" << e << "' in:\n" << r.err;
  // Nothing written, nothing changed (no output, no temp file) beyond the run's log.
  const auto after = snapshot(dir_);
  for (const auto& [file, bytes] : after) {
    auto it = before.find(file);
    EXPECT_TRUE(it != before.end()) << "left behind: " << file;
    if (it != before.end()) {
      EXPECT_TRUE(it->second == bytes) << "changed: " << file;
    }
  }
  for (const auto& [file, bytes] : before) EXPECT_TRUE(after.count(file)) << "removed: " << file;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInputs, ::testing::ValuesIn(corpus()),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

TEST(BadInputCorpus, HoldsAtLeastFortyCases) { EXPECT_GE(corpus().size(), 40u); }

}  // namespace
}  // namespace hf
