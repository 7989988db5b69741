// One real scan's loose files -> a one-subject scan set whose template is the scan's own mesh (`headforge import`,
// issue 5). No registration to another template is done: the scan's topology becomes the template. The procedure
// and its limits are in docs/datasets.md.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/io/mesh/mesh.h"

namespace hf::data {

struct ImportOptions {
  std::filesystem::path mesh;          // OBJ or PLY with UVs (one atlas in [0, 1])
  std::filesystem::path C;             // reflectance, sRGB
  std::filesystem::path S, N;          // specular, tangent-space normals: linear data maps, required by the format
  std::filesystem::path displacement;  // optional; linear
  std::string scale;                   // "" = the mesh is in cm; else a positive number multiplying positions
  std::string attribution;             // licence/credit text of the scan
  std::string id;                      // subject id; "" = the template name
  std::string name;                    // template and scan-set name; "" = the mesh file's stem
  std::filesystem::path out;           // the scan-set folder to create (must not exist)
};

// A head (or bust) in cm spans this much along its largest bounding-box side; outside it the units are wrong.
inline constexpr double kHeadExtentMinCm = 10.0;
inline constexpr double kHeadExtentMaxCm = 100.0;

// Welds vertices with bit-identical positions (a scan split at UV seams): the first occurrence keeps its index
// order; face corners keep their UVs, which are renumbered in order of first use (duplicates by value merged), as
// read_mesh numbers them, so the written OBJ reads back identical.
io::TriMesh weld_exact_positions(const io::TriMesh& mesh);

struct ImportResult {
  int64_t file_vertices = 0, welded_vertices = 0, triangles = 0;
  int64_t uv_overlap_texels = 0;  // texel centres of the mask raster covered by more than one triangle
  int64_t mask_res = 0;
  double scale = 1.0;
};

// Validates every input (all problems in one hf::Error naming each file and what was expected), then builds the
// scan set in a temporary folder beside `out` and renames it to `out`; on any failure nothing is left behind.
ImportResult import_scan(const ImportOptions& opt);

}  // namespace hf::data
