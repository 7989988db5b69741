// headforge render and export (issue 14): a head folder rendered (one view, a turntable strip, --size, every light
// and view) and exported (glTF and OBJ); not a head, a bad map or an unwritable output exits 1 with one
// "headforge: error:" line naming it and writes nothing; bad options exit 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "framework/io/image/image.h"
#include "tests/support/cli_run.h"
#include "tests/support/expect_has.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_head.h"

namespace hf {
namespace {

namespace fs = std::filesystem;

class RenderExportCli : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    test::write_test_head(dir_ / "head");
  }
  test::CliResult run(const std::string& args) const { return test::run_headforge(args, dir_); }
};

TEST_F(RenderExportCli, RenderWritesOneViewOrAStrip) {
  test::CliResult r = run("render head --out front.png --size 40 32");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "front.png\n");
  io::ImageInfo info = io::probe_image(dir_ / "front.png");
  EXPECT_EQ(info.width, 40);
  EXPECT_EQ(info.height, 32);
  EXPECT_EQ(info.channels, 3);
  EXPECT_EQ(info.pixel_type, "uint8");
  r = run("render head --out strip.png --size 24 24 --turntable 4 --light rim");
  ASSERT_EQ(r.code, 0) << r.err;
  info = io::probe_image(dir_ / "strip.png");
  EXPECT_EQ(info.width, 96);
  EXPECT_EQ(info.height, 24);
  for (const char* view_light : {"front --light overcast", "three-quarter", "profile --light rim", "back"}) {
    r = run(std::string("render head --out v.png --size 16 16 --view ") + view_light);
    EXPECT_EQ(r.code, 0) << view_light << ": " << r.err;
  }
  r = run("render --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_HAS(r.out, "--turntable");
}

TEST_F(RenderExportCli, ExportWritesGlbAndObj) {
  test::CliResult r = run("export head --format gltf --out head.glb");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "head.glb\n");
  EXPECT_GT(fs::file_size(dir_ / "head.glb"), 1000u);
  r = run("export head --format obj --out obj");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "obj/head.obj"));
  r = run("export --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_HAS(r.out, "--format");
}

TEST_F(RenderExportCli, BadInputsExitOneNamingThem) {
  const auto fails = [&](const std::string& args, const std::string& what) {
    const test::CliResult r = run(args);
    EXPECT_EQ(r.code, 1) << args << ": " << r.err;
    EXPECT_HAS(r.err, "headforge: error: ");
    EXPECT_HAS(r.err, what);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  fs::create_directories(dir_ / "empty");
  for (const std::string verb : {"render empty --out x.png", "export empty --format gltf --out x.glb",
                                 "export empty --format obj --out x"})
    fails(verb, "empty is not a head folder: no mesh.obj");
  fails("render nowhere --out x.png", "nowhere is not a head folder");
  test::write_test_head(dir_ / "wide");
  io::write_image(dir_ / "wide/maps/specular_S.png", Tensor::full({1, 8, 16}, 0.5));
  fails("render wide --out x.png", "specular_S.png");
  fails("export wide --format gltf --out x.glb", "specular_S.png");
  fails("export wide --format obj --out x", "specular_S.png");
  fails("render head --out missing/x.png", "missing");
  fails("export head --format gltf --out missing/x.glb", "missing");
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
  EXPECT_FALSE(fs::exists(dir_ / "x.glb"));
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

TEST_F(RenderExportCli, BadOptionsExitTwo) {
  for (const char* args : {"render head", "render head --out x.png --view top", "render head --out x.png --light disco",
                           "render head --out x.png --size 0 10", "render head --out x.png --size 10",
                           "render head --out x.png --turntable 0", "render --out x.png", "export head --out x.glb",
                           "export head --format fbx --out x", "export head --format gltf"}) {
    const test::CliResult r = run(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_HAS(r.err, "headforge: error: ");
  }
}

}  // namespace
}  // namespace hf
