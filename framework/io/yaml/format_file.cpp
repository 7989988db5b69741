#include "framework/io/yaml/format_file.h"

#include "framework/core/error.h"

namespace hf::io {

YAML::Node load_format_file(const std::filesystem::path& file, const std::string& what, const std::string& kind,
                            const std::string& format, int64_t max_version, const std::string& missing_hint) {
  const std::string name = file.string();
  std::error_code ec;
  HF_CHECK(std::filesystem::is_regular_file(file, ec), what, " '", name, "' not found", missing_hint);
  YAML::Node root;
  try {
    root = YAML::LoadFile(name);
  } catch (const YAML::Exception& e) {
    HF_FAIL(what, " '", name, "': not valid YAML (", e.what(), ")");
  }
  bool ours = false;
  try {
    ours = root.IsMap() && root["format"] && root["format"].as<std::string>() == format;
  } catch (const YAML::Exception&) {
  }
  HF_CHECK(ours, what, " '", name, "': not a headforge ", kind, " file (expected format: ", format, ")");
  int64_t version = 0;
  try {
    version = root["version"].as<int64_t>();
  } catch (const YAML::Exception& e) {
    HF_FAIL(what, " '", name, "': version: ", e.what());
  }
  HF_CHECK(version >= 1 && version <= max_version, what, " '", name, "': version ", version,
           ", this build reads versions 1 to ", max_version);
  return root;
}

}  // namespace hf::io
