// `headforge prepare`: --check on a valid and an invalid set, a written dataset, exit 1 with every problem listed
// and no file left behind.
#include <gtest/gtest.h>

#include <fstream>

#include "framework/io/hdf5/h5file.h"
#include "tests/support/cli_run.h"
#include "tests/support/temp_dir.h"
#include "tests/support/tiny_scan_set.h"

namespace hf {
namespace {

namespace fs = std::filesystem;

class PrepareCliTest : public test::TempDirTest {};

TEST_F(PrepareCliTest, CheckReportsAValidSetAndWritesNothing) {
  test::write_tiny_scan_set(dir_ / "scans");
  const auto r = test::run_headforge("prepare --scans scans --out data.h5 --check", dir_);
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* part : {"subjects: 6", "classes age: young (2) adult (2) old (2)", "maps C: 32x32x3 uint8 (6)", "valid"})
    EXPECT_NE(r.out.find(part), std::string::npos) << "'" << part << "' not in:\n" << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "data.h5"));
}

TEST_F(PrepareCliTest, WritesTheDataset) {
  test::write_tiny_scan_set(dir_ / "scans");
  const auto r = test::run_headforge("prepare --scans scans --out data.h5 --res 16 --res 32 --pca-components 3 --seed 7", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("prepare: validated 6 subjects"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("wrote data.h5"), std::string::npos) << r.out;
  const io::H5File f = io::H5File::open(dir_ / "data.h5");
  EXPECT_EQ(f.shape("/maps/16/A"), (std::vector<int64_t>{6, 16, 16, 3}));
  EXPECT_EQ(f.shape("/pca/32/components"), (std::vector<int64_t>{3, 32 * 32 * 3}));
  EXPECT_EQ(f.attr_int("/", "split_seed"), 7);
}

TEST_F(PrepareCliTest, ProblemsExitOneListAllAndLeaveNoFile) {
  test::write_tiny_scan_set(dir_ / "scans");
  fs::remove(dir_ / "scans/subjects/s1001/C.png");
  fs::remove(dir_ / "scans/subjects/s1004/N.png");
  const auto check = test::run_headforge("prepare --scans scans --check", dir_);
  EXPECT_EQ(check.code, 1);
  EXPECT_NE(check.out.find("2 problems:"), std::string::npos) << check.out;
  const auto r = test::run_headforge("prepare --scans scans --out data.h5", dir_);
  EXPECT_EQ(r.code, 1);
  for (const char* part : {"2 problems, nothing written", "subject s1001: maps.C", "subject s1004: maps.N"})
    EXPECT_NE(r.err.find(part), std::string::npos) << "'" << part << "' not in:\n" << r.err;
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().filename(), "scans") << e.path();
}

}  // namespace
}  // namespace hf
