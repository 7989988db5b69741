// pipeline.yaml reading and writing (layout in pipeline_file.h).
#include "models/pipeline/pipeline_file.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "framework/core/error.h"
#include "framework/core/sha256.h"
#include "framework/io/yaml/format_file.h"
#include "framework/train/run_dir.h"

namespace hf::pipeline {

namespace fs = std::filesystem;

const PipelineStage* PipelineFile::find(const std::string& stage) const {
  for (const PipelineStage& s : stages)
    if (s.stage == stage) return &s;
  return nullptr;
}

std::vector<const PipelineStage*> PipelineFile::all_of(const std::string& stage) const {
  std::vector<const PipelineStage*> out;
  for (const PipelineStage& s : stages)
    if (s.stage == stage) out.push_back(&s);
  return out;
}

fs::path PipelineFile::checkpoint_of(const std::string& stage) const {
  const PipelineStage* s = find(stage);
  HF_CHECK(s, "pipeline '", pipeline_file_path(dir).string(), "': no ", stage, " stage");
  return (dir / s->checkpoint).lexically_normal();
}

fs::path pipeline_file_path(const fs::path& pipe) {
  std::error_code ec;
  return fs::is_directory(pipe, ec) ? pipe / "pipeline.yaml" : pipe;
}

PipelineFile read_pipeline_file(const fs::path& pipe) {
  const fs::path file = pipeline_file_path(pipe);
  const std::string name = file.string();
  const YAML::Node root = io::load_format_file(file, "pipeline", "pipeline", kPipelineFormat, kPipelineVersion,
                                               " (a folder written by headforge train configs/*/pipeline.yaml holds "
                                               "pipeline.yaml)");
  PipelineFile p;
  p.dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  try {
    HF_CHECK(root["stages"] && root["stages"].IsMap() && root["stages"].size() > 0, "pipeline '", name,
             "': no stages map");
    for (const auto& kv : root["stages"]) {
      PipelineStage s;
      s.name = kv.first.as<std::string>();
      for (const char* key : {"stage", "checkpoint", "params_sha256"})
        HF_CHECK(kv.second[key], "pipeline '", name, "': stages.", s.name, " has no ", key);
      s.stage = kv.second["stage"].as<std::string>();
      s.config = kv.second["config"] ? kv.second["config"].as<std::string>() : "";
      s.checkpoint = kv.second["checkpoint"].as<std::string>();
      s.params_sha256 = kv.second["params_sha256"].as<std::string>();
      p.stages.push_back(s);
    }
    const YAML::Node r = root["resolutions"];
    HF_CHECK(r && r["G"] && r["C"] && r["output"], "pipeline '", name, "': resolutions needs G, C and output");
    p.res_G = r["G"].as<int64_t>();
    p.res_C = r["C"].as<int64_t>();
    p.res_output = r["output"].as<int64_t>();
    if (r["superres"]) p.res_superres = r["superres"].as<std::vector<int64_t>>();
    p.untrained = root["untrained"] && root["untrained"].as<bool>();
  } catch (const YAML::Exception& e) {
    HF_FAIL("pipeline '", name, "': ", e.what());
  }
  return p;
}

void write_pipeline_file(const fs::path& dir, const PipelineFile& p) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "format" << YAML::Value << kPipelineFormat << YAML::Key << "version"
    << YAML::Value << kPipelineVersion << YAML::Key << "stages" << YAML::Value << YAML::BeginMap;
  for (const PipelineStage& s : p.stages)
    e << YAML::Key << s.name << YAML::Value << YAML::BeginMap << YAML::Key << "stage" << YAML::Value << s.stage
      << YAML::Key << "config" << YAML::Value << YAML::DoubleQuoted << s.config << YAML::Key << "checkpoint"
      << YAML::Value << YAML::DoubleQuoted << s.checkpoint << YAML::Key << "params_sha256" << YAML::Value
      << s.params_sha256 << YAML::EndMap;
  e << YAML::EndMap << YAML::Key << "resolutions" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "G"
    << YAML::Value << p.res_G << YAML::Key << "C" << YAML::Value << p.res_C;
  if (!p.res_superres.empty()) e << YAML::Key << "superres" << YAML::Value << YAML::Flow << p.res_superres;
  e << YAML::Key << "output" << YAML::Value << p.res_output << YAML::EndMap;
  if (p.untrained) e << YAML::Key << "untrained" << YAML::Value << true;
  e << YAML::EndMap;
  train::write_file_atomic(dir / "pipeline.yaml",
                           "# A trained headforge pipeline (layout in models/pipeline/pipeline_file.h)\n" +
                               std::string(e.c_str()) + "\n");
}

std::string pipeline_sha256(const fs::path& pipe) {
  const fs::path file = pipeline_file_path(pipe);
  std::ifstream in(file, std::ios::binary);
  HF_CHECK(in, "pipeline '", file.string(), "': cannot read it");
  std::ostringstream os;
  os << in.rdbuf();
  return sha256_hex(os.str());
}

}  // namespace hf::pipeline
