// `headforge experiment table1|table2|table3` (paper §4–5, Tables 1–3; spec §9; issue 15): each table end to end on
// a prepared dataset — the checkpoints it needs (reused when the config names them, else trained with their small
// configs into OUT/), generated heads, renders, the metric with bootstrap intervals — into OUT/tableN.md,
// OUT/tableN.json and OUT/tableN.png, the paper's numbers beside ours, labelled "paper (private scans)".
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/bootstrap.h"
#include "framework/core/tensor.h"
#include "framework/io/config/config.h"

namespace hf::cli::tables {

// Every table config's keys (configs/experiments/tableN_*.yaml); one schema, each table reads what it needs.
Schema table_schema();

// One run of a table: its config, output folder and the steps every table shares.
class TableRun {
 public:
  TableRun(std::string table, const std::filesystem::path& config, const std::vector<std::string>& overrides,
           std::filesystem::path out, bool quiet);

  const std::string& table() const { return table_; }
  const Config& cfg() const { return cfg_; }
  const std::filesystem::path& out() const { return out_; }
  const std::filesystem::path& data() const { return data_; }
  uint64_t seed() const { return static_cast<uint64_t>(cfg_.get_int("seed")); }
  int64_t bootstrap_samples() const { return cfg_.get_int("bootstrap.samples"); }

  void say(const std::string& line) const;
  // A path key of the config, relative to the config file's folder unless absolute ("" stays "").
  std::filesystem::path config_path(const std::string& key) const;

  // checkpoints.pipeline, or the small pipeline (train.pipeline_config) trained into OUT/pipeline.
  std::filesystem::path pipeline();
  // checkpoints.<key>, or stage config `config_key` trained with `extra` overrides into OUT/<key>: its latest
  // checkpoint.
  std::filesystem::path stage_checkpoint(const std::string& key, const std::string& config_key,
                                         const std::vector<std::string>& extra);
  // `headforge generate ARGS --count heads --seed seed --out DIR` (in process); DIR is made anew.
  std::filesystem::path generate_heads(const std::string& name, const std::vector<std::string>& args);

  // Writes OUT/<table>.md, .json and, when `plot` is defined, .png (each atomically).
  void write_outputs(const std::string& markdown, const nlohmann::ordered_json& json, const Tensor* plot) const;

 private:
  std::string table_;
  Config cfg_;
  std::filesystem::path out_, data_;
  bool quiet_ = false;
};

// "12.34 [11.20, 13.50]" (the estimate and its interval), `digits` after the point.
std::string format_interval(const eval::BootstrapInterval& b, int digits);
nlohmann::ordered_json interval_json(const eval::BootstrapInterval& b);

void run_table1(TableRun& run);  // FID on renders: ours, ours unconditioned, the UV-space baseline
void run_table2(TableRun& run);  // nearest-neighbour L2: data-data and generated-data, geometry and M
void run_table3(TableRun& run);  // lip-hue error: ours against the HSV baseline

}  // namespace hf::cli::tables
