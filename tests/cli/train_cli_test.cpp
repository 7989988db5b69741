// The CLI surface of configs: train --dry-run / --list-keys, config errors, info, the verbs still to land, exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/cli_run.h"
#include "tests/support/source_root.h"
#include "tests/support/expect_has.h"

namespace hf {
namespace {

namespace fs = std::filesystem;
using test::run_headforge;

const fs::path kRoot = hf::test::source_root();

TEST(TrainCli, DryRunPrintsTheResolvedConfig) {
  auto r = run_headforge("train configs/small/regression.yaml train.steps=5 optim.lr=1e-3 --dry-run", kRoot);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_HAS(r.out, "stage: regression\n");
  EXPECT_HAS(r.out, "  steps: 5\n");
  EXPECT_HAS(r.out, "  lr: 0.001\n");
  EXPECT_HAS(r.out, "  beta2: 0.999\n");  // defaults filled
  EXPECT_HAS(r.out, "  name: regression\n");
  EXPECT_EQ(r.err, "");
}

TEST(TrainCli, ListKeys) {
  auto r = run_headforge("train configs/small/regression.yaml --list-keys", kRoot);
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* key : {"data", "run.seed", "run.dir", "run.name", "train.steps", "train.batch",
                          "train.checkpoint_every", "train.keep_last", "model.sizes", "model.activation", "optim.lr"})
    EXPECT_HAS(r.out, std::string("\n") + key + " ");
  EXPECT_HAS(r.out, "tanh|relu");
  EXPECT_HAS(r.out, "list<int>");
}

TEST(TrainCli, ConfigErrorsExit1AndStartNothing) {
  auto r = run_headforge("train configs/small/regression.yaml train.steps=abc --out /nonexistent/run", kRoot);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "headforge: error: override 'train.steps=abc': train.steps: expected an integer >= 1, got \"abc\"\n");
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists("/nonexistent/run"));

  const fs::path dir = fs::temp_directory_path() / ("hf-train-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "defaults: [" << (kRoot / "configs/small/base.yaml").string()
                                  << "]\nstage: regression\nmodel:\n  type: mlp\n  sizes: [2, 1]\n  activaton: relu\n";
  r = run_headforge("train bad.yaml --dry-run", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "headforge: error: bad.yaml:6: model.activaton: unknown key (did you mean model.activation?)\n");
  r = run_headforge("train missing.yaml", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "config file 'missing.yaml' not found");
  fs::remove_all(dir);
}

TEST(TrainCli, UsageErrorsExit2) {
  EXPECT_EQ(run_headforge("train", kRoot).code, 2);
  EXPECT_EQ(run_headforge("train configs/small/regression.yaml --log-level loud", kRoot).code, 2);
  EXPECT_EQ(run_headforge("train configs/small/regression.yaml --no-such-flag", kRoot).code, 2);
  EXPECT_EQ(run_headforge("no-such-verb", kRoot).code, 2);
}

TEST(InfoCli, ConfigAsYamlAndJson) {
  auto r = run_headforge("info configs/small/regression.yaml", kRoot);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_HAS(r.out, "sizes: [2, 32, 32, 1]");
  r = run_headforge("info configs/small/regression.yaml --json", kRoot);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "config");
  EXPECT_EQ(j["stage"], "regression");
  EXPECT_EQ(j["config"]["train"]["steps"], 300);
  EXPECT_EQ(j["config"]["model"]["sizes"], nlohmann::json::array({2, 32, 32, 1}));
  EXPECT_EQ(j["config"]["optim"]["lr"], 0.01);
  EXPECT_EQ(j["config"]["data"], "");
  r = run_headforge("info no/such/file", kRoot);
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "info: 'no/such/file' not found");
}

TEST(Cli, EveryVerbHasHelp) {
  auto r = run_headforge("--help", kRoot);
  EXPECT_EQ(r.code, 0);
  for (const char* verb : {"synth", "import", "prepare", "train", "encode", "generate", "retone", "edit", "render",
                           "export", "maps", "eval", "experiment", "info", "demo"}) {
    EXPECT_HAS(r.out, std::string("  ") + verb);
    EXPECT_EQ(run_headforge(std::string(verb) + " --help", kRoot).code, 0) << verb;
  }
  EXPECT_HAS(run_headforge("train --help", kRoot).out, "--dry-run");
}

// The stage registry's entries, each with its line of help.
TEST(TrainCli, HelpListsTheRegisteredStages) {
  auto r = run_headforge("train --help", kRoot);
  EXPECT_EQ(r.code, 0);
  EXPECT_HAS(r.out, "Stages:");
  EXPECT_HAS(r.out, "  regression    an MLP fitted to a fixed synthetic 2-D regression");
  EXPECT_HAS(r.out, "  geometry      the part-based mesh VAE F");
  EXPECT_HAS(r.out, "  skin_tone     G_A: skin tone A");
}

}  // namespace
}  // namespace hf
