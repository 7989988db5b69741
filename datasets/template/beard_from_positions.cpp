// A beard mask from 3D positions (beard_from_positions.h).
#include "datasets/template/beard_from_positions.h"

#include <cmath>

#include "datasets/template/uv_raster.h"
#include "framework/core/error.h"

namespace hf::data {

Tensor beard_mask_from_positions(const io::TriMesh& mesh, int64_t res) {
  HF_CHECK(res >= 8, "beard mask: the resolution should be at least 8, got ", res);
  HF_CHECK(mesh.has_uvs() && !mesh.positions.empty(), "beard mask: the mesh needs positions and UVs");
  const auto& P = mesh.positions;
  size_t tip = 0;
  for (size_t v = 1; v < P.size(); ++v)
    if (P[v][2] > P[tip][2]) tip = v;
  const int64_t V = mesh.num_vertices();
  Tensor label = Tensor::zeros({V, 1});
  float* l = label.data<float>();
  for (size_t v = 0; v < P.size(); ++v) {
    const double dx = std::abs(P[v][0] - P[tip][0]), dy = P[v][1] - P[tip][1], dz = P[v][2] - P[tip][2];
    const bool lips = dx < 2.0 && dy > -3.4 && dy < -1.7;
    l[v] = dy < -1.2 && dy > -11.0 && dx < 6.5 && dz > -9.0 && !lips ? 1.f : 0.f;
  }
  const Tensor map = vertex_attribute_map(rasterize_uv(mesh, res, res), mesh, label, 0.f);  // [1, R, R]
  Tensor out = Tensor::zeros({res, res}, DType::u8);
  const float* m = map.data<float>();
  uint8_t* o = out.data<uint8_t>();
  for (int64_t i = 0; i < res * res; ++i) o[i] = m[i] >= 0.5f ? 1 : 0;
  return out;
}

}  // namespace hf::data
