// headforge info PATH [--json]: describes what PATH is. One function per kind of path; describe() picks by kind.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "experiments/cli/verbs.h"
#include "experiments/stages/stages.h"
#include "framework/core/error.h"
#include "datasets/dataset/describe_dataset.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/checkpoint/describe.h"
#include "framework/io/config/training.h"
#include "framework/train/run_summary.h"

namespace hf::cli {

namespace fs = std::filesystem;

namespace {

struct InfoOptions {
  std::string path;
  bool json = false;
};

enum class PathKind { Config, Checkpoint, Dataset, Run, Unknown };

PathKind classify(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (fs::is_regular_file(p) && (ext == ".yaml" || ext == ".yml")) return PathKind::Config;
  // A .h5 file is a checkpoint unless its root says it is a prepared dataset.
  if (fs::is_regular_file(p) && data::is_dataset_file(p)) return PathKind::Dataset;
  if (fs::is_regular_file(p) && (ext == ".h5" || io::is_checkpoint_file(p))) return PathKind::Checkpoint;
  if (train::is_run_dir(p)) return PathKind::Run;
  return PathKind::Unknown;
}

// The config's resolved values as JSON, typed by the schema: numbers, booleans, strings, arrays.
nlohmann::ordered_json config_json(const Config& cfg) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const KeySpec& k : cfg.keys()) {
    nlohmann::ordered_json* at = &out;
    std::string rest = k.key;
    for (size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1))
      at = &(*at)[rest.substr(0, dot)];
    nlohmann::ordered_json& v = (*at)[rest];
    switch (k.type) {
      case KeyType::Int: v = cfg.get_int(k.key); break;
      case KeyType::Float: v = cfg.get_double(k.key); break;
      case KeyType::Bool: v = cfg.get_bool(k.key); break;
      case KeyType::String:
      case KeyType::Path:
      case KeyType::Enum: v = cfg.get_string(k.key); break;
      case KeyType::IntList: v = cfg.get_list<int64_t>(k.key); break;
      case KeyType::FloatList: v = cfg.get_list<double>(k.key); break;
      case KeyType::StringList: v = cfg.get_list<std::string>(k.key); break;
    }
  }
  return out;
}

// A training config: its resolved values (every default filled in).
void info_config(const fs::path& p, bool json) {
  stages::register_all();
  const Config cfg = load_training_config(p);
  if (json) {
    nlohmann::ordered_json out = {{"kind", "config"}, {"path", p.string()}, {"stage", cfg.type_of("")},
                          {"config", config_json(cfg)}};
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "# " << p.string() << ": a training config of stage " << cfg.type_of("") << ", resolved\n"
              << cfg.dump();
  }
}

// A checkpoint: counters, model type, every stored tensor (name -> shape), params_sha256. A truncated or
// foreign file fails naming it.
void info_checkpoint(const fs::path& p, bool json) {
  const nlohmann::json d = io::describe_checkpoint(p);
  if (json) {
    std::cout << d.dump(2) << "\n";
  } else {
    std::cout << io::format_checkpoint_description(d);
  }
}

// A prepared dataset: provenance, subjects, split, labels, maps and template (the maps are not read).
void info_dataset(const fs::path& p, bool json) {
  const nlohmann::ordered_json d = data::describe_dataset(p);
  if (json) {
    std::cout << d.dump(2) << "\n";
  } else {
    std::cout << data::format_dataset_description(d);
  }
}

// A run directory: a summary of its stats.jsonl and its checkpoints.
void info_run(const fs::path& p, bool json) {
  const nlohmann::json d = train::describe_run(p);
  if (json) {
    std::cout << d.dump(2) << "\n";
  } else {
    std::cout << train::format_run_description(d);
  }
}

void describe(const InfoOptions& o) {
  const fs::path p = o.path;
  std::error_code ec;
  HF_CHECK(fs::exists(p, ec), "info: '", o.path, "' not found");
  switch (classify(p)) {
    case PathKind::Config: return info_config(p, o.json);
    case PathKind::Checkpoint: return info_checkpoint(p, o.json);
    case PathKind::Dataset: return info_dataset(p, o.json);
    case PathKind::Run: return info_run(p, o.json);
    case PathKind::Unknown: break;
  }
  HF_FAIL("info: cannot tell what '", o.path, "' is (expected a config file .yaml, a checkpoint or dataset .h5 or a run directory)");
}

}  // namespace

void register_info(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand("info", "Describe a config, a checkpoint, a prepared dataset or a run directory");
  sub->add_option("path", o->path, "The file or directory to describe")->required();
  sub->add_flag("--json", o->json, "Print JSON on stdout instead of text");
  sub->callback([o] { describe(*o); });
}

}  // namespace hf::cli
