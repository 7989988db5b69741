// What `headforge info` shows for a run directory: a summary of its stats.jsonl and its checkpoints.
#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace hf::train {

// Whether `dir` looks like a run directory (it holds stats.jsonl, config.yaml or checkpoints/).
bool is_run_dir(const std::filesystem::path& dir);
// {"kind": "run", "path", "git_revision", "ticks", "last_step", "images_seen", "epoch", "time_s",
//  "images_per_s", "losses" (of the last tick), "checkpoints": [{"file", "step"}], "latest"}. A line of
// stats.jsonl that is not a JSON object throws hf::Error naming the file and the line, except a cut
// final line (a killed write), which is skipped.
nlohmann::json describe_run(const std::filesystem::path& dir);
std::string format_run_description(const nlohmann::json& d);

}  // namespace hf::train
