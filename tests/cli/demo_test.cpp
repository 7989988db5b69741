// `headforge demo` runs the pipeline so far end to end on a small synthetic set.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/cli_run.h"
#include "tests/support/temp_dir.h"

namespace hf {
namespace {

class DemoCli : public test::TempDirTest {};

TEST_F(DemoCli, RunsSynthPrepareTrainAndGenerate) {
  const auto r = test::run_headforge("demo --out out --subjects 8 --res 16 --epochs 1 --quiet", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("SYNTHETIC"), std::string::npos) << r.out;
  for (const char* f : {"out/scans/manifest.yaml", "out/dataset.h5", "out/geometry/checkpoints/latest.h5",
                        "out/head/mesh.obj", "out/head/preview.png"})
    EXPECT_TRUE(std::filesystem::exists(dir_ / f)) << f;
  // Run again into the same folder: the earlier demo's output is replaced.
  const auto again = test::run_headforge("demo --out out --subjects 8 --res 16 --epochs 1 --quiet", dir_);
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "out/head/preview.png"));
  // A non-empty folder the demo did not make is refused, and left as it was.
  std::filesystem::create_directories(dir_ / "mine");
  std::ofstream(dir_ / "mine" / "notes.txt") << "keep me";
  const auto refused = test::run_headforge("demo --out mine --quiet", dir_);
  EXPECT_EQ(refused.code, 1);
  EXPECT_NE(refused.err.find("exists and is not empty"), std::string::npos) << refused.err;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "mine" / "notes.txt"));
}

}  // namespace
}  // namespace hf
