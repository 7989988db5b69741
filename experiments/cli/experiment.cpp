// headforge experiment table1|table2|table3 --config FILE [key=value ...] [--out DIR] (paper Tables 1–3; issue 15):
// one of the paper's tables end to end on a prepared dataset. The tables themselves: experiment_table{1,2,3}.cpp.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "experiments/cli/experiment_tables.h"
#include "experiments/cli/verbs.h"
#include "framework/core/error.h"

namespace hf::cli {

namespace {

struct ExperimentOptions {
  std::string table, config, out = "results";
  std::vector<std::string> overrides;
  bool quiet = false;
};

void run_experiment(const ExperimentOptions& o) {
  for (const std::string& kv : o.overrides)
    HF_CHECK(kv.find('=') != std::string::npos && kv.front() != '=', "experiment: '", kv,
             "' is not a key=value override");
  tables::TableRun run(o.table, o.config, o.overrides, o.out, o.quiet);
  if (o.table == "table1") tables::run_table1(run);
  if (o.table == "table2") tables::run_table2(run);
  if (o.table == "table3") tables::run_table3(run);
}

}  // namespace

void register_experiment(CLI::App& app) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* sub = app.add_subcommand(
      "experiment", "Reproduce a paper table end to end: table1 (FID on renders), table2 (nearest-neighbour L2), "
                    "table3 (lip-hue error against HSV)");
  sub->add_option("table", o->table, "table1, table2 or table3")
      ->required()
      ->check(CLI::IsMember({"table1", "table2", "table3"}));
  sub->add_option("overrides", o->overrides, "key=value overrides of the config (e.g. heads=16 data=FILE.h5)");
  sub->add_option("--config", o->config, "The table's config (configs/experiments/tableN_small.yaml)")
      ->required();
  sub->add_option("--out", o->out, "Output folder: tableN.md, tableN.json, tableN.png and what the table trains and "
                                   "renders (default results/)");
  sub->add_flag("--quiet", o->quiet, "No progress lines on stderr");
  sub->callback([o] { run_experiment(*o); });
}

}  // namespace hf::cli
