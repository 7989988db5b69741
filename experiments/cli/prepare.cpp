// headforge prepare --scans DIR --out FILE.h5 [--res R ...] [--pca-components K] [--test-fraction F] [--seed S]
// [--check] [--quiet]: a scan set -> an HDF5 dataset (issue 5; datasets/prepare/prepare.h, docs/datasets.md).
// --check validates and prints a summary on stdout without writing: exit 0 when valid, 1 (problems listed) if not.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "datasets/prepare/prepare.h"
#include "experiments/cli/verbs.h"
#include "framework/core/error.h"

namespace hf::cli {

namespace {

struct PrepareCliOptions {
  std::string scans, out;
  std::vector<int64_t> res;
  int64_t pca_components = 15;
  double test_fraction = 0.1;
  uint64_t seed = 0;
  bool check = false, quiet = false;
};

void run_prepare(const PrepareCliOptions& o) {
  if (o.check) {
    const data::ScanSetCheck chk = data::check_scan_set(o.scans);
    std::cout << chk.summary();
    if (!chk.ok()) set_exit_code(1);
    return;
  }
  HF_CHECK(!o.out.empty(), "prepare: --out FILE.h5 is required (or --check to validate only)");
  data::PrepareOptions p;
  if (!o.res.empty()) p.resolutions = o.res;
  p.pca_components = o.pca_components;
  p.test_fraction = o.test_fraction;
  p.seed = o.seed;
  p.progress = !o.quiet;
  data::prepare_dataset(o.scans, o.out, p);
  std::cout << "prepare: wrote " << o.out << "\n";
}

}  // namespace

void register_prepare(CLI::App& app) {
  auto o = std::make_shared<PrepareCliOptions>();
  CLI::App* cmd = app.add_subcommand("prepare", "Scan set -> HDF5 dataset (maps, masks, split); --check validates only");
  cmd->add_option("--scans", o->scans, "The scan-set folder (with manifest.yaml)")->required();
  cmd->add_option("--out", o->out, "The HDF5 file to write");
  cmd->add_option("--res", o->res, "Map resolution(s) R (R x R); several allowed (default 256)");
  cmd->add_option("--pca-components", o->pca_components, "Principal components of A (default 15)");
  cmd->add_option("--test-fraction", o->test_fraction, "Test share when the manifest gives no split (default 0.1)");
  cmd->add_option("--seed", o->seed, "Seed of that split (default 0)");
  cmd->add_flag("--check", o->check, "Validate and print a summary; write nothing");
  cmd->add_flag("--quiet", o->quiet, "No progress lines on stderr");
  cmd->callback([o] { run_prepare(*o); });
}

}  // namespace hf::cli
