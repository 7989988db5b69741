// Stage `pipeline`: the stages' configs planned, checked and trained in order (layout in pipeline_run.h).
#include "experiments/stages/pipeline_run.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <iostream>
#include <set>

#include "experiments/stages/stages.h"
#include "framework/core/error.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/config/training.h"
#include "framework/train/run_dir.h"
#include "framework/train/stage_registry.h"
#include "models/pipeline/pipeline_file.h"
#include "models/pipeline/superres_levels.h"

namespace hf::stages {

namespace fs = std::filesystem;

namespace {

// The stage types a pipeline trains once each, in order; then any number of super-resolution stages.
const std::vector<std::string>& pipeline_stage_types() {
  static const std::vector<std::string> types{"geometry",    "texture",  "skin_tone",
                                              "reflectance", "specular", "displacement"};
  return types;
}
constexpr const char* kSuperresStage = "superres";

// The resolved config of a planned stage.
Config config_of(const PipelineStageConfig& s) { return load_training_config(s.config, s.overrides); }

// The SR levels the planned superres stages make (errors name the pipeline config).
std::vector<pipeline::SuperresLevel> plan_levels(const fs::path& config, const std::vector<PipelineStageConfig>& plan) {
  int64_t res_G = 0, res_C = 0;
  std::vector<pipeline::SuperresNetwork> networks;
  for (const PipelineStageConfig& s : plan) {
    if (s.stage == "texture") res_G = config_of(s).get_int("res");
    if (s.stage == "reflectance") res_C = config_of(s).get_int("res");
    if (s.stage != kSuperresStage) continue;
    const Config cfg = config_of(s);
    networks.push_back({s.name, cfg.get_list<std::string>("maps"), cfg.get_int("res"), cfg.get_int("scale")});
  }
  return pipeline::superres_levels(res_G, res_C, networks, config.string());
}

// --random-init: the stage's untrained model written as its run's one checkpoint (step 0) with config.yaml.
fs::path write_untrained_stage(const PipelineStageConfig& s, const Config& cfg, const fs::path& dir) {
  const train::Stage& stage = train::StageRegistry::global().at(s.stage);
  HF_CHECK(stage.untrained, "--random-init: stage ", s.stage, " (", s.name, ") cannot make an untrained model");
  const train::UntrainedModel m = stage.untrained(cfg);
  const train::RunDir run(dir);
  fs::create_directories(run.checkpoints());
  train::write_file_atomic(run.config(), cfg.dump());
  io::Checkpoint ck;
  ck.model_type = cfg.type_of("model");
  ck.config_yaml = cfg.dump();
  ck.git_revision = train::git_revision();
  ck.model = io::module_state(*m.model);
  if (m.ema) ck.ema = io::module_state(*m.ema);
  const fs::path file = run.checkpoint(0);
  io::save_checkpoint(file, ck);
  run.update_latest(file);
  return file;
}

Schema pipeline_schema() {
  Schema s;
  s.add(KeySpec::one_of("stage", {"pipeline"}, std::nullopt, "this config trains a whole pipeline"));
  s.add(KeySpec::string_list("stages", std::nullopt,
                             "the stages' configs, relative to this file, in training order (geometry first)")
            .items_at_least(1));
  return s;
}

std::string key_of(const std::string& override_text) {
  const size_t eq = override_text.find('=');
  HF_CHECK(eq != std::string::npos && eq > 0, "override '", override_text, "': expected key=value");
  return override_text.substr(0, eq);
}

}  // namespace

bool is_pipeline_config(const fs::path& config) {
  try {
    const YAML::Node root = YAML::LoadFile(config.string());
    return root.IsMap() && root["stage"] && root["stage"].IsScalar() && root["stage"].as<std::string>() == "pipeline";
  } catch (const YAML::Exception&) {
    return false;  // load_training_config reports the file's own error
  }
}

std::vector<PipelineStageConfig> plan_pipeline(const fs::path& config, const std::vector<std::string>& overrides,
                                               const fs::path& out) {
  register_all();
  const Config cfg = Config::load(config, {}, pipeline_schema());
  const fs::path base = config.parent_path();
  std::vector<PipelineStageConfig> plan;
  std::set<std::string> names;
  for (const std::string& file : cfg.get_list<std::string>("stages")) {
    PipelineStageConfig s;
    s.config = (base / file).lexically_normal();
    s.name = s.config.stem().string();
    HF_CHECK(names.insert(s.name).second, config.string(), ": stages: two configs named '", s.name,
             "' (each stage's run folder is its config's stem)");
    s.stage = load_training_config(s.config).type_of("");
    plan.push_back(s);
  }
  // Every stage type of a pipeline once, geometry before texture (G is conditioned on F's z_g).
  for (const std::string& type : pipeline_stage_types()) {
    const auto n = std::count_if(plan.begin(), plan.end(), [&](const auto& s) { return s.stage == type; });
    HF_CHECK(n == 1, config.string(), ": stages: ", n, " ", type, " configs, a pipeline needs exactly one");
  }
  for (const PipelineStageConfig& s : plan)
    HF_CHECK(s.stage == kSuperresStage || std::find(pipeline_stage_types().begin(), pipeline_stage_types().end(),
                                                    s.stage) != pipeline_stage_types().end(),
             config.string(), ": stages: ", s.config.string(), " trains stage '", s.stage, "', not one of a pipeline's");
  auto index_of = [&](const std::string& type) {
    return std::find_if(plan.begin(), plan.end(), [&](const auto& s) { return s.stage == type; }) - plan.begin();
  };
  HF_CHECK(index_of("geometry") < index_of("texture"), config.string(),
           ": stages: the geometry stage must come before the texture stage (G is conditioned on F)");

  // Overrides: "<name>.key=value" for one stage, "key=value" for every stage that has the key.
  std::vector<std::set<std::string>> keys(plan.size());
  for (size_t i = 0; i < plan.size(); ++i)
    for (const KeySpec& k : Config::resolve_keys(plan[i].config, {}, training_schema())) keys[i].insert(k.key);
  for (const std::string& o : overrides) {
    const std::string key = key_of(o);
    bool used = false;
    for (size_t i = 0; i < plan.size() && !used; ++i)
      if (key.rfind(plan[i].name + ".", 0) == 0) {
        plan[i].overrides.push_back(o.substr(plan[i].name.size() + 1));
        used = true;
      }
    if (used) continue;
    for (size_t i = 0; i < plan.size(); ++i)
      if (keys[i].count(key)) {
        plan[i].overrides.push_back(o);
        used = true;
      }
    HF_CHECK(used, "override '", o, "': no stage of the pipeline ", config.string(), " has the key '", key,
             "' (for one stage: <name>.", key, "=..., <name> one of its configs' stems)");
  }
  PipelineStageConfig& texture = plan[static_cast<size_t>(index_of("texture"))];
  const fs::path geometry = out / plan[static_cast<size_t>(index_of("geometry"))].name / "checkpoints/latest.h5";
  texture.overrides.insert(texture.overrides.begin(), "geometry=" + geometry.string());
  for (const PipelineStageConfig& s : plan) {  // every error before anything trains
    try {
      config_of(s);
    } catch (const Error& e) {
      HF_FAIL("pipeline ", config.string(), ": stage ", s.name, ": ", e.what());
    }
  }
  plan_levels(config, plan);
  return plan;
}

PipelineOutcome run_pipeline(const fs::path& config, const std::vector<std::string>& overrides, const RunFlags& flags) {
  HF_CHECK(!flags.out.empty(), "train ", config.string(), ": a pipeline needs --out PIPE (its folder)");
  HF_CHECK(flags.resume.empty() || flags.resume == "auto", "--resume ", flags.resume,
           ": a pipeline resumes with --resume auto (the first unfinished stage continues)");
  HF_CHECK(flags.init.empty(), "--init: not with a pipeline (to fine-tune one stage, train its config alone)");
  HF_CHECK(!flags.random_init || flags.resume.empty(), "--random-init: not with --resume (nothing trains)");
  const fs::path pipe = fs::absolute(flags.out).lexically_normal();
  const std::vector<PipelineStageConfig> plan = plan_pipeline(config, overrides, pipe);
  std::error_code ec;
  fs::create_directories(pipe, ec);
  HF_CHECK(fs::is_directory(pipe), "--out '", pipe.string(), "': cannot create the folder (", ec.message(), ")");
  if (flags.random_init)
    for (const PipelineStageConfig& s : plan)
      HF_CHECK(train::RunDir(pipe / s.name).list_checkpoints().empty(), "--random-init: '", (pipe / s.name).string(),
               "' holds checkpoints already (write the untrained pipeline into a new folder)");
  pipeline::PipelineFile file;
  file.untrained = flags.random_init;
  auto record = [&](const PipelineStageConfig& s, const fs::path& last) {
    file.stages.push_back({s.name, s.stage, fs::absolute(s.config).lexically_normal().string(),
                           fs::relative(last, pipe).string(),
                           io::tensors_sha256(io::load_checkpoint(last).model.parameters)});
  };
  for (size_t i = 0; i < plan.size(); ++i) {
    const PipelineStageConfig& s = plan[i];
    const Config cfg = config_of(s);
    RunFlags f = flags;
    f.out = pipe / s.name;
    if (s.stage == "texture") file.res_G = cfg.get_int("res");
    if (s.stage == "reflectance") file.res_C = cfg.get_int("res");
    if (flags.random_init) {
      if (!flags.quiet)
        std::cerr << "headforge: pipeline stage " << i + 1 << "/" << plan.size() << ": " << s.name << " (" << s.stage
                  << "), untrained weights\n";
      const fs::path last = write_untrained_stage(s, cfg, f.out);
      record(s, last);
      continue;
    }
    // --resume auto: a stage with checkpoints continues (or says it has finished), one without starts.
    if (flags.resume == "auto" && train::RunDir(f.out).list_checkpoints().empty()) f.resume.clear();
    if (!flags.quiet)
      std::cerr << "headforge: pipeline stage " << i + 1 << "/" << plan.size() << ": " << s.name << " (" << s.stage
                << ", " << s.config.string() << ")\n";
    const auto trainer = train::StageRegistry::global().at(s.stage).create(cfg, stage_trainer_options(cfg, f));
    if (trainer->run() == train::RunOutcome::interrupted) {
      std::cerr << "headforge: pipeline stopped in stage " << s.name << "; continue with --resume auto\n";
      return PipelineOutcome::interrupted;
    }
    const auto checkpoints = train::RunDir(f.out).list_checkpoints();
    HF_CHECK(!checkpoints.empty(), "pipeline: stage ", s.name, " left no checkpoint in ", f.out.string());
    const fs::path& last = checkpoints.back().second;
    record(s, last);
  }
  for (const pipeline::SuperresLevel& l : plan_levels(config, plan)) file.res_superres.push_back(l.res);
  file.res_output = file.res_superres.empty() ? file.res_C : file.res_superres.back();
  pipeline::write_pipeline_file(pipe, file);
  return PipelineOutcome::finished;
}

}  // namespace hf::stages
