// What `headforge info DATASET.h5` prints: a prepared dataset's provenance, subjects, split, labels, maps and
// template, read without loading the maps themselves.
#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace hf::data {

// Whether `file` is an HDF5 file whose root says it is a headforge dataset (no exception).
bool is_dataset_file(const std::filesystem::path& file);

// kind, format, version, synthetic, attribution, source, subjects, split {train, test}, labels {name: {class:
// count}}, maps {res: {name: shape}}, alphas, template {name, hash, vertices, faces}. Errors name the file.
nlohmann::ordered_json describe_dataset(const std::filesystem::path& file);

// The same as indented text for a terminal.
std::string format_dataset_description(const nlohmann::ordered_json& d);

}  // namespace hf::data
