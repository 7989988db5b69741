// A tiny scan set made in code for the scan-set and prepare tests: a grid head template (n x n vertices, UVs over
// the whole atlas, parts and masks by region) and subjects whose meshes are rigidly moved, slightly deformed copies
// and whose maps are small smooth images.
#pragma once
#include <filesystem>
#include <string>

#include "datasets/scan_set/scan_set.h"

namespace hf::test {

struct TinyScanSetOptions {
  int subjects = 6;
  int grid = 6;         // template vertices per side
  int mask_res = 16;    // template mask resolution
  int map_res = 32;     // subject map resolution
  bool with_M = false;
  bool with_displacement = false;
  bool with_alpha = false;   // C_alpha family with alphas {0.5, 2}
  bool with_splits = false;  // every 3rd subject test
};

// The template alone.
data::HeadTemplate tiny_template(int grid = 6, int mask_res = 16);

// Writes a whole scan set (manifest, template, meshes, maps) under dir and returns what was written.
data::ScanSet write_tiny_scan_set(const std::filesystem::path& dir, const TinyScanSetOptions& opt = {});

}  // namespace hf::test
