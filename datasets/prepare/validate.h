// Validation of a whole scan set before `prepare` writes anything (issue 5): every problem is collected, not only
// the first. Checked: the manifest (scan_set.h: keys, classes, ids, splits, template files), then per subject the
// mesh (exists, reads, the template's topology, finite positions) and each map (exists, reads, square like the
// template's atlas, the channel count below, finite values in float files), then the set as a whole (M given for
// all subjects or none, a split given for all or none, a non-empty training split).
// Channel counts: C, C_alpha, N and M 3; S and displacement 1 (or 3, reduced by the channel mean).
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "datasets/scan_set/scan_set.h"
#include "framework/io/image/image.h"
#include "framework/io/mesh/mesh.h"

namespace hf::data {

struct ScanSetCheck {
  ScanSet set;
  std::vector<std::string> problems;
  std::vector<io::TriMesh> meshes;                          // [S], read while checking (empty on problems)
  std::vector<std::map<std::string, io::ImageInfo>> maps;   // [S]: map name (or "C_alpha.<a>") -> what the file holds

  bool ok() const { return problems.empty(); }
  // Subjects, classes with their counts, maps and the resolutions found; the problems when there are any.
  std::string summary() const;
};

ScanSetCheck check_scan_set(const std::filesystem::path& dir);

// The channel counts a map may have (C, C_alpha, S, N, M, displacement).
std::vector<int64_t> allowed_channels(const std::string& map);

}  // namespace hf::data
