// The Lee Perry-Smith scan in ../shared (CC BY 3.0) as `headforge import` takes it: the files, and the scale that
// makes its 8.56-unit bust 30 cm.
#pragma once
#include <filesystem>
#include <string>

#include "datasets/scan_set/import_scan.h"
#include "tests/support/cli_run.h"

namespace hf::test {

// The licence file's text without its CRLF line endings and trailing newlines: the attribution that travels with
// the data (manifest, HDF5, figures).
inline std::string lee_perry_smith_licence(const std::filesystem::path& shared) {
  std::string s = slurp(shared / "data/lee-perry-smith/LeePerrySmith_License.txt"), out;
  for (char c : s)
    if (c != '\r') out += c;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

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
