// `headforge eval lip-hue` (issue 15; spec §9.3) end to end on a quick pipeline (2 steps a stage, tiny widths, 32^2
// maps; the pattern of pipeline_test.cpp): one JSON object with ours and HSV, mean and std over heads x 5 pairs,
// reproducible for a seed; usage and input errors.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "datasets/prepare/prepare.h"
#include "experiments/stages/pipeline_run.h"
#include "tests/support/cli_run.h"
#include "tests/support/source_root.h"
#include "tests/support/tiny_scan_set.h"

namespace hf::stages {
namespace {

namespace fs = std::filesystem;

class LipHueVerbTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    suite_ = fs::temp_directory_path() / ("hf-lip-hue-" + std::to_string(::getpid()));
    fs::remove_all(suite_);
    test::TinyScanSetOptions so;
    so.grid = 24;
    so.subjects = 8;
    so.with_M = so.with_displacement = so.with_alpha = true;
    test::write_tiny_scan_set(suite_ / "scans", so);
    data::PrepareOptions po;
    po.resolutions = {32};
    data::prepare_dataset(suite_ / "scans", suite_ / "data.h5", po);
    const std::vector<std::string> o{
        "data=" + (suite_ / "data.h5").string(), "res=32", "train.epochs=0", "train.steps=2",
        "train.checkpoint_every=0", "geometry.model.cheb_k=2", "geometry.train.batch=4",
        "geometry.model.full_factors=[4]", "geometry.model.part_factors=[2]", "geometry.model.encoder_channels=[4]",
        "geometry.model.decoder_channels=[4]", "texture.model.z_dim=4", "texture.model.w_dim=8",
        "texture.model.mapping_layers=1", "texture.model.d_mapping_layers=1", "texture.model.channel_base=64",
        "texture.model.channel_max=8", "texture.train.batch=4", "model.depth=4", "model.ngf=4", "model.init_gain=1",
        "discriminator.n_layers=2", "discriminator.ndf=4", "displacement.patch=16"};
    ASSERT_EQ(run_pipeline(test::source_root() / "configs/small/pipeline.yaml", o,
                           {.out = suite_ / "pipe", .resume = "", .init = "", .log_level = "info", .quiet = true}),
              PipelineOutcome::finished);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(suite_, ec);
  }
  static test::CliResult headforge(const std::string& args) { return test::run_headforge(args, suite_); }
  static std::string base() {
    return "eval lip-hue --pipeline '" + (suite_ / "pipe").string() + "' --data '" + (suite_ / "data.h5").string() +
           "'";
  }
  static fs::path suite_;
};

fs::path LipHueVerbTest::suite_;

TEST_F(LipHueVerbTest, ReportsOursAndHsvOverHeadsTimesFiveNeighbours) {
  const auto r = headforge(base() + " --heads 2 --alphas 0.5,2 --seed 4 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["metric"], "lip_hue");
  EXPECT_EQ(j["heads"], 2);
  EXPECT_EQ(j["neighbours"], 5);
  EXPECT_EQ(j["pairs"], 10);
  EXPECT_EQ(j["res"], 32);
  EXPECT_EQ(j["alphas"], nlohmann::json::array({0.5, 2.0}));
  EXPECT_TRUE(j["synthetic"].get<bool>());
  for (const char* side : {"ours", "hsv"}) {
    const double mean = j[side]["mean"], std = j[side]["std"];
    EXPECT_TRUE(std::isfinite(mean) && std::isfinite(std)) << side;
    EXPECT_GE(mean, 0.0);
    EXPECT_LE(mean, 0.5);  // the circular distance of hues in [0, 1]
    EXPECT_GE(std, 0.0);
  }
  // The HSV fit matches the target's mean skin colour far better than C_src did.
  EXPECT_LT(j["hsv_fit_residual_delta_e"].get<double>(), 0.5 * j["source_target_skin_delta_e"].get<double>() + 1e-6);
  // Reproducible for a seed; the text form says the same numbers.
  const auto again = headforge(base() + " --heads 2 --alphas 0.5,2 --seed 4 --json");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out), j);
  const auto text = headforge(base() + " --heads 2 --alphas 0.5,2 --seed 4");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("ours"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("SYNTHETIC"), std::string::npos) << text.out;
}

TEST_F(LipHueVerbTest, BadInputs) {
  EXPECT_EQ(headforge(base() + " --alphas 1").code, 2);
  EXPECT_EQ(headforge("eval lip-hue --data x.h5").code, 2);  // no --pipeline
  const auto missing = headforge("eval lip-hue --pipeline '" + (suite_ / "pipe").string() + "' --data nope.h5");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("nope.h5"), std::string::npos) << missing.err;
  EXPECT_EQ(headforge(base() + " --heads 0").code, 1);
}

}  // namespace
}  // namespace hf::stages
