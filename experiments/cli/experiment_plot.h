// The tables' plots: a bar chart of each figure with its bootstrap interval as a whisker, labelled with OIIO's
// text renderer (DejaVu Sans, installed by setup.sh; without the font the bars are drawn unlabelled, with a warning).
#pragma once
#include <string>
#include <vector>

#include "framework/core/tensor.h"

namespace hf::cli::tables {

struct Bar {
  std::string label;
  double value = 0.0, low = 0.0, high = 0.0;  // low == high: no whisker
  bool paper = false;                          // the paper's number (drawn hatched grey, no whisker)
};

struct BarGroup {
  std::string title;  // one panel per group, side by side
  std::vector<Bar> bars;
};

// sRGB float32 [3, H, W]: one panel per group, each with its own y scale from 0.
Tensor bar_chart(const std::string& title, const std::vector<BarGroup>& groups);

}  // namespace hf::cli::tables
