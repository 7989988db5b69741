// `headforge demo` runs the whole artist workflow end to end on a small synthetic set (issue 14).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "framework/io/image/image.h"
#include "tests/support/cli_run.h"
#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"

namespace hf {
namespace {

class DemoCli : public test::TempDirTest {};

TEST_F(DemoCli, RunsTheWholeWorkflow) {
  // An earlier demo's folder (it holds the marker) is replaced: a stale file in it goes.
  std::filesystem::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / ".headforge-demo") << "earlier demo";
  std::ofstream(dir_ / "out" / "stale.txt") << "from the earlier demo";
  const auto r = test::run_headforge("demo --out out --subjects 8 --epochs 1 --quiet", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("SYNTHETIC"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out" / "stale.txt"));
  for (const char* f : {"out/scans/manifest.yaml", "out/dataset.h5", "out/pipeline/pipeline.yaml",
                        "out/heads/head0/preview.png", "out/heads/head3/head.glb", "out/heads/head3/maps/normal_N.png",
                        "out/retone/alpha_0.5/maps/color_A.png", "out/retone/alpha_2.5/preview.png",
                        "out/edit/head1_no_beard/maps/reflectance_C.png", "out/turntable.png", "out/index.html"})
    EXPECT_TRUE(std::filesystem::exists(dir_ / f)) << f;
  const std::string html = test::slurp(dir_ / "out/index.html");
  EXPECT_NE(html.find("SYNTHETIC"), std::string::npos);
  EXPECT_NE(html.find("heads/head2/head.glb"), std::string::npos);
  // With ../shared present, the paper's own use case: the real scan's head folder and its beard erased, credited.
  if (test::shared_dir()) {
    for (const char* f : {"out/real_scan/scan.h5", "out/real_scan/head/head.glb", "out/real_scan/head/masks/beard.png",
                          "out/real_scan/head_no_beard/preview.png", "out/real_scan/head_no_beard/three_quarter.png"})
      EXPECT_TRUE(std::filesystem::exists(dir_ / f)) << f;
    EXPECT_NE(html.find("Lee Perry-Smith is licensed under a Creative Commons Attribution 3.0"), std::string::npos);
    EXPECT_NE(test::slurp(dir_ / "out/real_scan/head_no_beard/head.yaml").find("triplegangers"), std::string::npos);
    // Prepared at the demo's 64^2, its C brought to the pipeline's 256^2 by SR (H stays at G's 64^2), edit too.
    for (const char* h : {"out/real_scan/head", "out/real_scan/head_no_beard"}) {
      EXPECT_EQ(io::probe_image(dir_ / h / "maps/reflectance_C.png").width, 256) << h;
      EXPECT_EQ(io::probe_image(dir_ / h / "maps/detail_H.png").width, 64) << h;
    }
  }
  // A non-empty folder the demo did not make is refused, and left as it was.
  std::filesystem::create_directories(dir_ / "mine");
  std::ofstream(dir_ / "mine" / "notes.txt") << "keep me";
  const auto refused = test::run_headforge("demo --out mine --quiet", dir_);
  EXPECT_EQ(refused.code, 1);
  EXPECT_NE(refused.err.find("exists and is not empty"), std::string::npos) << refused.err;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "mine" / "notes.txt"));
  EXPECT_EQ(test::run_headforge("demo --out other --res 32 --quiet", dir_).code, 1);
}

}  // namespace
}  // namespace hf
