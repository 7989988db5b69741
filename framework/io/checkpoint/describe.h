// What `headforge info` shows for a checkpoint: counters, model type, every stored tensor (name -> shape,
// optimiser state included), params_sha256, optimiser counters and scalars, random streams.
#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace hf::io {

// {"kind": "checkpoint", "path", "format_version", "model_type", "git_revision", "step", "images_seen",
//  "epoch", "elapsed_s", "params_sha256", "tensors": {name: shape}, "dtypes": {name: dtype},
//  "optimizers": {name: {"counters", "scalars"}}, "rngs": [names], "config": yaml}.
nlohmann::json describe_checkpoint(const std::filesystem::path& file);
// The same for a terminal: a few lines, one per tensor.
std::string format_checkpoint_description(const nlohmann::json& d);

}  // namespace hf::io
