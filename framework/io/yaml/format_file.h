// headforge's own small YAML files (latent.yaml, pipeline.yaml, head.yaml): a root map with `format: <name>` and
// `version: N`, read with every error naming the file.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <string>

namespace hf::io {

// The root of `file` after checking that it exists ("<what> 'FILE' not found<missing_hint>"), parses, has `format:
// <format>` ("not a headforge <kind> file") and a `version` in [1, max_version]. `what` starts every message
// ("latent file", "pipeline"), `kind` names the format in words ("latent", "pipeline").
YAML::Node load_format_file(const std::filesystem::path& file, const std::string& what, const std::string& kind,
                            const std::string& format, int64_t max_version, const std::string& missing_hint = "");

}  // namespace hf::io
