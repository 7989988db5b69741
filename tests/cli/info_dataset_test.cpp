// `headforge info` on a prepared dataset: its provenance, split, labels and maps, as text and as JSON.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "datasets/dataset/describe_dataset.h"
#include "datasets/prepare/prepare.h"
#include "tests/support/cli_run.h"
#include "tests/support/temp_dir.h"
#include "tests/support/tiny_scan_set.h"

namespace hf {
namespace {

class InfoDatasetTest : public test::TempDirTest {};

TEST_F(InfoDatasetTest, DescribesAPreparedDatasetAsTextAndJson) {
  test::write_tiny_scan_set(dir_ / "scans", {.subjects = 5, .with_alpha = true});
  data::PrepareOptions opt;
  opt.resolutions = {16};
  opt.pca_components = 3;
  opt.test_fraction = 0.2;
  data::prepare_dataset(dir_ / "scans", dir_ / "d.h5", opt);
  EXPECT_TRUE(data::is_dataset_file(dir_ / "d.h5"));

  auto r = test::run_headforge("info d.h5 --json", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "dataset");
  EXPECT_EQ(j["subjects"], 5);
  EXPECT_EQ(j["split"]["train"].get<int>() + j["split"]["test"].get<int>(), 5);
  EXPECT_EQ(j["split"]["test"], 1);
  EXPECT_EQ(j["maps"]["16"]["C"], (std::vector<int64_t>{5, 16, 16, 3}));
  EXPECT_EQ(j["alphas"].size(), 2u);
  EXPECT_TRUE(j["labels"].is_object());

  r = test::run_headforge("info d.h5", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("subjects:    5 (train 4, test 1)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("maps at 16:"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace hf
