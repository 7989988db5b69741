// The UV-space baseline's geometry encoding (paper §4, Table 1 "Baseline"; spec §8): a head's vertex positions
// rasterised into UV by the template's atlas as a 3-channel position map, normalised by a mean and scale recorded
// with the model, and the geometry read back off a map at each template vertex's UV (bilinear; a vertex with
// several UVs — a seam duplicate — takes the mean of its samples).
// Charts are extended by kChartExtension texels: an uncovered texel centre within that distance of a triangle takes
// the affine continuation of the nearest triangle, so a lookup at a chart-border vertex reads the chart's own
// geometry, not the background. The bilinear lookup continues linearly past the outermost texel centres. Both keep an affine field
// exact: a map of a mesh whose positions are affine in UV reads back its vertices to rounding.
#pragma once
#include <array>
#include <cstdint>

#include "framework/core/tensor.h"
#include "framework/io/mesh/mesh.h"

namespace hf::uv_baseline {

inline constexpr int64_t kChartExtension = 2;

// position map = (x - mean) / scale, per axis the same scale.
struct PositionEncoding {
  std::array<float, 3> mean{0.f, 0.f, 0.f};
  float scale = 1.f;
};

// Over vertices [N, V, 3] (the training subjects, dataset units): the per-axis mean and the largest |x - mean|, so
// the maps lie in [-1, 1].
PositionEncoding fit_position_encoding(const Tensor& vertices);

// vertices [N, V, 3] on mesh's topology -> normalised position maps float32 [N, 3, res, res]; 0 where no chart
// (extended) reaches.
Tensor position_maps(const io::TriMesh& mesh, const Tensor& vertices, const PositionEncoding& enc, int64_t res);

// A normalised position map [3, R, R] -> vertices float32 [V, 3] in the dataset's units.
Tensor read_vertices(const Tensor& map, const io::TriMesh& mesh, const PositionEncoding& enc);

}  // namespace hf::uv_baseline
