// headforge info PATH [--json]: describes what PATH is. One function per kind of path; describe() picks by kind.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "experiments/cli/verbs.h"
#include "experiments/stages/stages.h"
#include "framework/core/error.h"
#include "framework/io/config/training.h"

namespace hf::cli {

namespace fs = std::filesystem;

namespace {

struct InfoOptions {
  std::string path;
  bool json = false;
};

enum class PathKind { Config, Unknown };

PathKind classify(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (fs::is_regular_file(p) && (ext == ".yaml" || ext == ".yml")) return PathKind::Config;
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

void describe(const InfoOptions& o) {
  const fs::path p = o.path;
  std::error_code ec;
  HF_CHECK(fs::exists(p, ec), "info: '", o.path, "' not found");
  switch (classify(p)) {
    case PathKind::Config: return info_config(p, o.json);
    case PathKind::Unknown: break;
  }
  HF_FAIL("info: cannot tell what '", o.path, "' is (expected a config file, .yaml)");
}

}  // namespace

void register_info(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand("info", "Describe a config (and, as they land, a checkpoint, dataset or run)");
  sub->add_option("path", o->path, "The file or directory to describe")->required();
  sub->add_flag("--json", o->json, "Print JSON on stdout instead of text");
  sub->callback([o] { describe(*o); });
}

}  // namespace hf::cli
