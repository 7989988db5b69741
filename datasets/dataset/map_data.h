// Reading the maps of a prepared dataset (`/maps/<R>/…`, `/masks/<R>/…`, `/alphas`, `/normalisation/<R>`; layout in
// docs/datasets.md) for the texture stages: the texture generator G and the translators read their inputs here.
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "framework/core/tensor.h"

namespace hf::io {
class H5File;
}

namespace hf::data {

struct MapData {
  std::filesystem::path file;
  int64_t res = 0;
  // name -> float32 [S, C, R, R], channels first as the networks take them; "A_alpha" is [S, K_alpha, 3, R, R].
  std::map<std::string, Tensor> maps;
  std::map<std::string, Tensor> masks;  // skin, lips, eyes, brows, beard -> uint8 [R, R], 0/1
  std::vector<double> alphas;           // /alphas (empty when the dataset has no C_alpha family)
  std::vector<std::string> ids;         // [S]
  std::vector<uint8_t> split;           // [S]: 0 train, 1 test
  double texel_cm = 0;                  // /normalisation/<R>@texel_cm
  std::string template_hash;            // /template@hash
  bool synthetic = false;

  int64_t num_subjects() const { return static_cast<int64_t>(ids.size()); }
  std::vector<int64_t> indices(uint8_t which) const;  // subjects of the train (0) or test (1) split
  // The map `name`, an error naming the file and the dataset path when it was not read.
  const Tensor& map(const std::string& name) const;
};

// Opens `file` and checks the root attributes (format, version): an error naming the file otherwise.
io::H5File open_dataset(const std::filesystem::path& file);

// The resolutions R with a /maps/<R> group, ascending.
std::vector<int64_t> map_resolutions(const io::H5File& f);

// Reads the maps `names` (any of C, A, A_alpha, H, M, S, N, displacement) at resolution `res`, with the masks,
// split, ids, alphas and texel size. A missing resolution is an error listing those the file has; a missing map
// (A_alpha without a C_alpha family included) or one of the wrong shape is an error naming the dataset path.
MapData read_map_data(const std::filesystem::path& file, int64_t res, const std::vector<std::string>& names);

}  // namespace hf::data
