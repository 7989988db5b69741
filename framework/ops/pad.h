// Padding with torch.nn.functional.pad's layout: pads = (before, after) pairs starting from the last
// dimension. Built from slice_backward / index_select / add, so every derivative order comes for free.
#pragma once
#include <vector>

#include "framework/core/tensor.h"

namespace hf {

// zeros: constant `value` (0 by default); reflect: mirror without repeating the edge (pad < size);
// replicate: repeat the edge element.
enum class PadMode { zeros, reflect, replicate };

Tensor pad(const Tensor& x, const std::vector<int64_t>& pads, PadMode mode = PadMode::zeros, double value = 0.0);

}  // namespace hf
