// Super-resolution's (low, high) pairs from a prepared dataset (paper §3.5; issue 13), for training and for the
// held-out figures: the high-resolution targets are /maps/<res>/<map> of a split, the inputs the same maps at
// /maps/<res / scale>/ when the dataset has that resolution, else degrade() of the targets (blur, bicubic shrink).
// Values are network values: map / map_scale (1 for [0, 1] maps, the training split's largest |displacement| for
// displacement), all maps stacked along the batch (map-major).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/core/tensor.h"

namespace hf::superres {

struct SuperresPairs {
  Tensor lo, hi;                     // [M S, C, r, r], [M S, C, R, R]
  std::vector<std::string> maps;     // the maps in order
  std::vector<double> map_scale;     // one a map
  int64_t subjects = 0;              // S: subjects of the split, per map
  int64_t channels = 0;
  bool lo_from_dataset = false;      // the dataset held /maps/<r>/
  double texel_cm = 0;
};

// split 0 train, 1 test. map_scale empty: computed from the training split (displacement) or 1, else used as
// given (the checkpoint's). Errors name the file, the map and what was expected (channel counts that differ, a
// missing map, non-finite values, an empty split).
SuperresPairs read_superres_pairs(const std::filesystem::path& file, const std::vector<std::string>& maps,
                                  int64_t res, int64_t scale, double blur, uint8_t split,
                                  std::vector<double> map_scale = {});

}  // namespace hf::superres
