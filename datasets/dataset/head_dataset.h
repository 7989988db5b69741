// Reading a prepared dataset (the HDF5 file `headforge prepare` writes; layout in docs/datasets.md) for training
// and evaluation. The geometry part: aligned vertices, labels, split and the template.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "datasets/template/head_template.h"
#include "framework/core/tensor.h"

namespace hf::data {

inline constexpr const char* kDatasetFormat = "headforge-dataset";
inline constexpr int64_t kDatasetVersion = 1;

struct Label {
  std::string name;                  // "age", "gender", "ethnicity", ...
  std::vector<std::string> classes;  // class names, indexed by value
  std::vector<int64_t> values;       // [S]
};

struct GeometryData {
  std::filesystem::path file;
  Tensor vertices;                   // float32 [S, V, 3], cm, aligned to the template
  std::vector<std::string> ids;      // [S]
  std::vector<Label> labels;
  std::vector<uint8_t> split;        // [S]: 0 train, 1 test
  HeadTemplate tmpl;
  bool synthetic = false;
  std::string attribution;

  int64_t num_subjects() const { return vertices.defined() ? vertices.size(0) : 0; }
  std::vector<int64_t> indices(uint8_t which) const;  // subjects of the train (0) or test (1) split
};

// Checks the root attributes (format, version), every shape against the template, and label values against
// their classes; errors name the file and the dataset.
GeometryData read_geometry_data(const std::filesystem::path& file);

}  // namespace hf::data
