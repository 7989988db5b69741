// One subject of a prepared dataset (the HDF5 file `headforge prepare` writes; layout in docs/datasets.md), read on
// its own for `generate --subject` (issue 14: a head folder from a real scan): its aligned mesh on the dataset's
// template, its labels and the dataset's attribution, and its maps and masks at a resolution the dataset has.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "datasets/template/head_template.h"
#include "framework/core/tensor.h"
#include "framework/io/mesh/mesh.h"

namespace hf::data {

struct SubjectData {
  std::filesystem::path file;
  std::string id;
  int64_t index = 0;                 // its row in /ids
  HeadTemplate tmpl;                 // the dataset's template (any: built-in, ICT-FaceKit, an imported scan's own)
  io::TriMesh mesh;                  // the template's faces and UVs with the subject's aligned vertices (cm)
  std::vector<std::pair<std::string, std::string>> classes;  // label -> class name, /labels order
  std::string attribution;           // the dataset's /@attribution (a real scan's CC BY text), may be empty
  bool synthetic = false;
  std::vector<int64_t> resolutions;  // those with maps, ascending (never empty)
};

// Errors name the file: not a headforge dataset, no maps at all, no subject `id` (the ids are listed, the first few).
SubjectData read_subject(const std::filesystem::path& file, const std::string& id);

// The subject's map `name` (C, A, H, M, S, N, displacement) at `res`, float32 [C, R, R] channels first; errors name
// the dataset path when the resolution or the map is missing.
Tensor read_subject_map(const SubjectData& s, int64_t res, const std::string& name);

// The texel length (cm) of the subject's maps at `res` (/normalisation/<R>@texel_cm); 0 when the dataset records none.
double read_subject_texel_cm(const SubjectData& s, int64_t res);

// The dataset's mask `name` (skin, lips, eyes, brows, beard) at `res`, uint8 [R, R] 0/1.
Tensor read_subject_mask(const SubjectData& s, int64_t res, const std::string& name);

}  // namespace hf::data
