// `headforge experiment table1|table2|table3` (issue 15): each table end to end on a quick pipeline (2 steps a stage,
// tiny widths, 32^2 maps), its markdown and JSON with the paper's numbers beside ours, and its bad inputs named.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/cli_run.h"
#include "tests/support/expect_has.h"
#include "tests/support/quick_pipeline.h"
#include "tests/support/source_root.h"
#include "tests/support/temp_dir.h"

namespace hf::stages {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = hf::test::source_root();

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

class ExperimentTest : public test::TempDirTest {
 protected:
  static void SetUpTestSuite() {
    suite_ = fs::temp_directory_path() / ("hf-experiment-" + std::to_string(::getpid()));
    fs::remove_all(suite_);
    ASSERT_NO_THROW(test::make_quick_pipeline(suite_));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(suite_, ec);
  }
  static test::CliResult headforge(const std::string& args) { return test::run_headforge(args, suite_); }
  static fs::path suite_;
};

fs::path ExperimentTest::suite_;

TEST_F(ExperimentTest, Table2WritesOursBesideThePaperWithIntervals) {
  const fs::path out = dir_ / "results";
  const test::CliResult r = headforge("experiment table2 --config '" +
                                      (kRoot / "configs/experiments/table2_small.yaml").string() + "' data='" +
                                      (suite_ / "data.h5").string() + "' checkpoints.pipeline='" +
                                      (suite_ / "pipe").string() + "' heads=3 bootstrap.samples=50 --quiet --out '" +
                                      out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(text_of(out / "table2.json"));
  EXPECT_EQ(j["generated_heads"], 3);
  EXPECT_EQ(j["res"], 32);
  EXPECT_EQ(j["training_subjects"].get<int>(), 8 - 1);  // the tiny set's split: one test subject
  for (const char* k : {"geometry_data_data_cm", "geometry_generated_data_cm", "M_data_data", "M_generated_data"}) {
    SCOPED_TRACE(k);
    const double v = j[k]["value"], lo = j[k]["low"], hi = j[k]["high"];
    EXPECT_TRUE(std::isfinite(v) && v > 0.0);
    EXPECT_LE(lo, v + 1e-12);
    EXPECT_GE(hi, v - 1e-12);
    EXPECT_EQ(j[k]["samples"], 50);
  }
  EXPECT_EQ(j["paper"]["geometry_data_data_cm"], 0.38);
  const std::string md = text_of(out / "table2.md");
  EXPECT_HAS(md, "paper (private scans)");
  EXPECT_HAS(md, "SYNTHETIC");
  EXPECT_HAS(md, "Does the paper's finding hold");
  EXPECT_TRUE(fs::is_regular_file(out / "table2.png"));
  EXPECT_TRUE(fs::is_regular_file(out / "heads/ours/0002/mesh.obj"));
}

// Table 1: the un-conditioned G and the UV baseline are trained (2 steps, tiny widths), every method's heads and the
// scans rendered by the one renderer, FIDs with random Inception weights labelled as such.
TEST_F(ExperimentTest, Table1TrainsWhatIsMissingAndLabelsRandomInception) {
  const fs::path out = dir_ / "results";
  const std::string tiny = "[train.epochs=0, train.steps=2, train.checkpoint_every=0, res=32, model.z_dim=4, "
                           "model.w_dim=8, model.mapping_layers=1, model.d_mapping_layers=1, model.channel_base=64, "
                           "model.channel_max=8, train.batch=4]";
  const test::CliResult r = headforge(
      "experiment table1 --config '" + (kRoot / "configs/experiments/table1_small.yaml").string() + "' data='" +
      (suite_ / "data.h5").string() + "' checkpoints.pipeline='" + (suite_ / "pipe").string() + "' 'train.overrides=" +
      tiny + "' heads=3 renders.views=[front] renders.size=32 renders.real_subjects=4 bootstrap.samples=20 --quiet "
      "--out '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(text_of(out / "table1.json"));
  ASSERT_EQ(j["rows"].size(), 3u);
  const char* methods[] = {"ours", "ours_unconditioned", "baseline"};
  for (size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(methods[k]);
    EXPECT_EQ(j["rows"][k]["method"], methods[k]);
    EXPECT_EQ(j["rows"][k]["renders"], 3);
    const double fid = j["rows"][k]["fid"]["value"];
    EXPECT_TRUE(std::isfinite(fid) && fid > 0.0);
    EXPECT_TRUE(fs::is_regular_file(out / "renders" / methods[k] / "0000_front.png"));
  }
  EXPECT_EQ(j["real_renders"], 4);
  EXPECT_EQ(j["comparable_to_published_fid"], false);
  EXPECT_EQ(j["rows"][2]["paper_fid"], 21.28);
  const std::string md = text_of(out / "table1.md");
  EXPECT_HAS(md, "not comparable to published FID");
  EXPECT_HAS(md, "paper (private scans)");
  EXPECT_HAS(md, "ours ≤ un-conditioned ≤ baseline");
  // The un-conditioned pipeline shares every stage but G.
  EXPECT_TRUE(fs::is_regular_file(out / "pipeline_unconditioned/pipeline.yaml"));
  EXPECT_TRUE(fs::is_regular_file(out / "uv_baseline/checkpoints/latest.h5"));
}

TEST_F(ExperimentTest, Table3ComparesOursWithHsvOnTheLips) {
  const fs::path out = dir_ / "results";
  const test::CliResult r = headforge("experiment table3 --config '" +
                                      (kRoot / "configs/experiments/table3_small.yaml").string() + "' data='" +
                                      (suite_ / "data.h5").string() + "' checkpoints.pipeline='" +
                                      (suite_ / "pipe").string() + "' heads=3 bootstrap.samples=30 --quiet --out '" +
                                      out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(text_of(out / "table3.json"));
  for (const char* side : {"ours", "hsv"})
    for (const char* stat : {"mean", "std"}) {
      SCOPED_TRACE(std::string(side) + " " + stat);
      const double v = j[side][stat]["value"];
      EXPECT_TRUE(std::isfinite(v) && v >= 0.0 && v <= 0.5);  // a circular distance in [0, 1] is at most 0.5
      EXPECT_LE(j[side][stat]["low"].get<double>(), v + 1e-12);
      EXPECT_GE(j[side][stat]["high"].get<double>(), v - 1e-12);
    }
  EXPECT_EQ(j["paper"]["hsv"]["mean"], 0.295);
  EXPECT_HAS(text_of(out / "table3.md"), "Does the paper's finding hold (ours below HSV)?");
  // Two alphas are needed.
  const test::CliResult bad = headforge("experiment table3 --config '" +
                                        (kRoot / "configs/experiments/table3_small.yaml").string() + "' data='" +
                                        (suite_ / "data.h5").string() + "' checkpoints.pipeline='" +
                                        (suite_ / "pipe").string() + "' lip_hue.alphas=[1] --out '" + out.string() +
                                        "'");
  EXPECT_EQ(bad.code, 1);
  EXPECT_HAS(bad.err, "lip_hue.alphas");
}

TEST_F(ExperimentTest, BadConfigsAreNamed) {
  const std::string t2 = (kRoot / "configs/experiments/table2_small.yaml").string();
  // The config of another table.
  test::CliResult r = headforge("experiment table1 --config '" + t2 + "' data='" + (suite_ / "data.h5").string() +
                                "' --out '" + (dir_ / "o").string() + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "experiment: table2, but the verb was `experiment table1`");
  // No dataset.
  r = headforge("experiment table2 --config '" + t2 + "' data=no/such.h5 --out '" + (dir_ / "o").string() + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "data: 'no/such.h5': file not found");
  // A missing config, an unknown table, an override that is not key=value.
  r = headforge("experiment table2 --config no/such.yaml");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "no/such.yaml");
  EXPECT_EQ(headforge("experiment table9 --config '" + t2 + "'").code, 2);
  r = headforge("experiment table2 --config '" + t2 + "' heads");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "'heads' is not a key=value override");
  r = headforge("experiment table2 --config '" + t2 + "' heads=1 data=x");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "heads");
}

}  // namespace
}  // namespace hf::stages
