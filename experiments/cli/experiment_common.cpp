// What every table of `headforge experiment` shares: its config, the checkpoints it reuses or trains, generated heads
// and the output files.
#include <cstdio>
#include <iostream>

#include "experiments/cli/experiment_tables.h"
#include "experiments/cli/run_verb.h"
#include "experiments/stages/pipeline_run.h"
#include "experiments/stages/stage_options.h"
#include "experiments/stages/stages.h"
#include "framework/core/error.h"
#include "framework/io/config/training.h"
#include "framework/io/image/image.h"
#include "framework/ops/index_rows.h"
#include "framework/ops/ops.h"
#include "framework/train/run_dir.h"
#include "framework/train/stage_registry.h"
#include "models/pipeline/pipeline_file.h"

namespace hf::cli::tables {

namespace fs = std::filesystem;

Schema table_schema() {
  Schema s;
  s.add(KeySpec::one_of("experiment", {"table1", "table2", "table3"}, std::nullopt,
                        "Which table this config reproduces (must match the verb's argument)"));
  s.add(KeySpec::path("data", std::nullopt, "The prepared dataset (headforge prepare) the table runs on"));
  s.add(KeySpec::integer("seed", 1, "Seed of the generated heads, the renders' order and the bootstrap").at_least(0));
  s.add(KeySpec::integer("heads", 32, "Generated heads per method").at_least(2));
  s.add(KeySpec::integer("res", 0, "Map resolution of the comparisons (0: the dataset's highest)").at_least(0));
  s.add(KeySpec::path("checkpoints.pipeline", "", "A trained pipeline folder (PIPE) to reuse; empty: train one"));
  s.add(KeySpec::path("checkpoints.texture_unconditioned", "",
                      "Table 1: a texture checkpoint trained with model.conditioning=none; empty: train one"));
  s.add(KeySpec::path("checkpoints.uv_baseline", "", "Table 1: a uv_baseline checkpoint; empty: train one"));
  s.add(KeySpec::path("train.pipeline_config", "../small/pipeline.yaml",
                      "The pipeline config a missing pipeline is trained with (relative to this file)"));
  s.add(KeySpec::path("train.texture_config", "../small/texture.yaml",
                      "The texture config a missing unconditioned G is trained with (relative to this file)"));
  s.add(KeySpec::path("train.uv_baseline_config", "../small/uv_baseline.yaml",
                      "The config a missing UV baseline is trained with (relative to this file)"));
  s.add(KeySpec::string_list("train.overrides", std::vector<std::string>{},
                             "key=value overrides for every training the table starts (e.g. [train.epochs=0, "
                             "train.steps=2] for a smoke run)"));
  s.add(KeySpec::string_list("renders.views", std::vector<std::string>{"front", "three-quarter"},
                             "Table 1: the camera views of every head (front, three-quarter, profile, back)")
            .items_at_least(1));
  s.add(KeySpec::integer("renders.size", 128, "Table 1: the renders' width and height in pixels").at_least(32));
  s.add(KeySpec::one_of("renders.light", {"studio", "rim", "overcast"}, "studio", "Table 1: the light preset"));
  s.add(KeySpec::integer("renders.real_subjects", 0,
                         "Table 1: training subjects rendered as the real set (0: all of them)")
            .at_least(0));
  s.add(KeySpec::path("fid.weights", "",
                      "Table 1: converted pytorch-fid weights (scripts/convert_weights.py --kind fid-inception); "
                      "empty: random-inception features, not comparable to published FID"));
  s.add(KeySpec::integer("fid.seed", 0, "Table 1: the random-inception seed when fid.weights is empty").at_least(0));
  s.add(KeySpec::float_list("lip_hue.alphas", std::vector<double>{1.0, 2.0},
                            "Table 3: the two skin-tone alphas (source, target)"));
  s.add(KeySpec::integer("bootstrap.samples", 200, "Resamples of every bootstrap interval").at_least(10));
  return s;
}

TableRun::TableRun(std::string table, const fs::path& config, const std::vector<std::string>& overrides, fs::path out,
                   bool quiet)
    : table_(std::move(table)), cfg_(Config::load(config, overrides, table_schema())), out_(std::move(out)),
      quiet_(quiet) {
  HF_CHECK(cfg_.get_string("experiment") == table_, config.string(), ": experiment: ", cfg_.get_string("experiment"),
           ", but the verb was `experiment ", table_, "` (give the ", table_, " config)");
  data_ = fs::absolute(cfg_.get_path("data"));
  std::error_code ec;
  HF_CHECK(fs::is_regular_file(data_, ec), config.string(), ": data: '", cfg_.get_path("data").string(),
           "': file not found (a dataset prepared with headforge prepare)");
  fs::create_directories(out_, ec);
  HF_CHECK(fs::is_directory(out_), "--out '", out_.string(), "': cannot create the folder (", ec.message(), ")");
}

void TableRun::say(const std::string& line) const {
  if (!quiet_) std::cerr << "headforge: experiment " << table_ << ": " << line << "\n";
}

fs::path TableRun::config_path(const std::string& key) const {
  const fs::path p = cfg_.get_path(key);
  if (p.empty() || p.is_absolute()) return p;
  return (cfg_.file().parent_path() / p).lexically_normal();
}

fs::path TableRun::pipeline() {
  const fs::path given = cfg_.get_path("checkpoints.pipeline");
  if (!given.empty()) {
    pipeline::read_pipeline_file(given);  // a bad pipeline fails here, naming its file
    return fs::absolute(given);
  }
  const fs::path pipe = fs::absolute(out_ / "pipeline");
  std::vector<std::string> overrides{"data=" + data_.string()};
  for (const std::string& o : cfg_.get_list<std::string>("train.overrides")) overrides.push_back(o);
  say("training the pipeline " + config_path("train.pipeline_config").string() + " into " + pipe.string());
  const auto outcome = stages::run_pipeline(config_path("train.pipeline_config"), overrides,
                                            {.out = pipe, .resume = "auto", .init = "", .log_level = "warn",
                                             .quiet = quiet_});
  HF_CHECK(outcome == stages::PipelineOutcome::finished, "experiment ", table_,
           ": the pipeline's training was interrupted; run the experiment again to continue it");
  return pipe;
}

fs::path TableRun::stage_checkpoint(const std::string& key, const std::string& config_key,
                                    const std::vector<std::string>& extra) {
  const fs::path given = cfg_.get_path("checkpoints." + key);
  if (!given.empty()) {
    std::error_code ec;
    HF_CHECK(fs::is_regular_file(given, ec), cfg_.file().string(), ": checkpoints.", key, ": '", given.string(),
             "': file not found");
    return fs::absolute(given);
  }
  const fs::path dir = fs::absolute(out_ / key);
  std::vector<std::string> overrides{"data=" + data_.string()};
  for (const std::string& o : extra) overrides.push_back(o);
  for (const std::string& o : cfg_.get_list<std::string>("train.overrides")) overrides.push_back(o);
  const fs::path config = config_path(config_key);
  stages::register_all();  // the stages' config types, as `train` registers them
  const Config cfg = load_training_config(config, overrides);
  say("training " + key + " (" + config.string() + ") into " + dir.string());
  stages::RunFlags flags{.out = dir, .resume = "", .init = "", .log_level = "warn", .quiet = quiet_};
  if (!train::RunDir(dir).list_checkpoints().empty()) flags.resume = "auto";  // continue an interrupted run
  const auto trainer =
      train::StageRegistry::global().at(cfg.type_of("")).create(cfg, stages::stage_trainer_options(cfg, flags));
  HF_CHECK(trainer->run() != train::RunOutcome::interrupted, "experiment ", table_, ": the training of ", key,
           " was interrupted; run the experiment again to continue it");
  const auto checkpoints = train::RunDir(dir).list_checkpoints();
  HF_CHECK(!checkpoints.empty(), "experiment ", table_, ": ", key, " left no checkpoint in ", dir.string());
  return checkpoints.back().second;
}

fs::path TableRun::generate_heads(const std::string& name, const std::vector<std::string>& args) {
  const fs::path dir = out_ / "heads" / name;
  std::error_code ec;
  fs::remove_all(dir, ec);
  std::vector<std::string> a{"generate"};
  a.insert(a.end(), args.begin(), args.end());
  a.insert(a.end(), {"--count", std::to_string(cfg_.get_int("heads")), "--seed", std::to_string(seed()), "--out",
                     dir.string()});
  say("generating " + std::to_string(cfg_.get_int("heads")) + " heads: " + name);
  run_verb("experiment " + table_, a);
  return dir;
}

void TableRun::write_outputs(const std::string& markdown, const nlohmann::ordered_json& json,
                             const Tensor* plot) const {
  train::write_file_atomic(out_ / (table_ + ".md"), markdown);
  train::write_file_atomic(out_ / (table_ + ".json"), json.dump(2) + "\n");
  if (plot) io::write_image(out_ / (table_ + ".png"), *plot);
}

std::string format_interval(const eval::BootstrapInterval& b, int digits) {
  char s[96];
  std::snprintf(s, sizeof s, "%.*f [%.*f, %.*f]", digits, b.estimate, digits, b.low, digits, b.high);
  return s;
}

nlohmann::ordered_json interval_json(const eval::BootstrapInterval& b) {
  return {{"value", b.estimate}, {"low", b.low}, {"high", b.high}, {"level", b.level}, {"samples", b.samples}};
}

}  // namespace hf::cli::tables
