// The Lee Perry-Smith scan in ../shared (CC BY 3.0) as `headforge import` takes it: the files, and the scale that
// makes its 8.56-unit bust 30 cm.
#pragma once
#include <filesystem>
#include <string>

#include "datasets/scan_set/import_scan.h"

namespace hf::test {

inline data::ImportOptions lee_perry_smith_import(const std::filesystem::path& shared, const std::filesystem::path& out,
                                                  const std::string& attribution) {
  const std::filesystem::path lps = shared / "data/lee-perry-smith";
  data::ImportOptions o;
  o.mesh = lps / "LeePerrySmith.obj";
  o.C = lps / "Map-COL.jpg";
  o.S = lps / "Map-SPEC.jpg";
  o.N = lps / "Infinite-Level_02_Tangent_SmoothUV.jpg";
  o.scale = "3.5";
  o.attribution = attribution;
  o.out = out;
  return o;
}

}  // namespace hf::test
