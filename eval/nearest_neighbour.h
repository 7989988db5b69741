// Nearest-neighbour L2 (spec §9.2; paper Table 2): how close generated heads sit to the training subjects, beside
// how close the training subjects sit to each other. Geometry: the smallest mean per-vertex distance in cm
// (geometry_metrics.h's nearest_neighbour_distance); M: the smallest RMS difference over texels and channels,
// found by an exact blocked GEMM search (||a||^2 + ||b||^2 - 2 a.b).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/core/tensor.h"

namespace hf::eval {

struct NearestRms {
  double mean = 0.0;               // over the queries
  std::vector<double> distance;    // per query: the RMS difference to its nearest reference
  std::vector<int64_t> nearest;    // per query: that reference's row
};

// queries [N, ...] and references [M, ...] of the same per-row size D (flattened): for each query the reference
// row with the smallest sqrt(||q - r||^2 / D), self excluded when exclude_same_index (queries = references).
// float64 products in blocks of `block` rows (each block cast from the float32 rows when it is used).
NearestRms nearest_rms_distance(const Tensor& queries, const Tensor& references, bool exclude_same_index = false,
                                int64_t block = 64);

// Generated heads read back from `generate` folders: DIR/*/mesh.obj (the template's V vertices, cm) and
// DIR/*/maps/melanin_M.exr (3 x R x R), sorted by folder name. Errors name the folder or file at fault.
struct GeneratedHeads {
  std::vector<std::string> folders;
  Tensor vertices;  // float32 [H, V, 3]
  Tensor melanin;   // float32 [H, 3, R, R]
};
GeneratedHeads read_generated_heads(const std::filesystem::path& dir, int64_t num_vertices, int64_t res);

}  // namespace hf::eval
