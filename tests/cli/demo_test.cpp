// `headforge demo` runs the pipeline so far end to end on a small synthetic set.
#include <gtest/gtest.h>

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
  const auto again = test::run_headforge("demo --out out --quiet", dir_);
  EXPECT_EQ(again.code, 1);
  EXPECT_NE(again.err.find("exists and is not empty"), std::string::npos) << again.err;
}

}  // namespace
}  // namespace hf
