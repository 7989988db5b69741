// The UV baseline's position maps and their vertex read-out (spec §8).
#include "models/uv_baseline/position_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "datasets/template/uv_raster.h"
#include "framework/core/error.h"

namespace hf::uv_baseline {

namespace {

// Texel-space coordinates of a UV: texel (r, c) has its centre at (c + 0.5, r + 0.5).
std::array<double, 2> texel_xy(const std::array<float, 2>& uv, int64_t res) {
  return {static_cast<double>(uv[0]) * res, (1.0 - static_cast<double>(uv[1])) * res};
}

// Barycentric weights of p in the triangle (a, b, c), outside it too (negative weights); false when degenerate.
bool barycentric(const std::array<std::array<double, 2>, 3>& t, double px, double py, std::array<double, 3>& w) {
  const double d = (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]);
  if (std::abs(d) < 1e-12) return false;
  w[1] = ((px - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (py - t[0][1])) / d;
  w[2] = ((t[1][0] - t[0][0]) * (py - t[0][1]) - (px - t[0][0]) * (t[1][1] - t[0][1])) / d;
  w[0] = 1.0 - w[1] - w[2];
  return true;
}

// Distance from p to the segment ab.
double segment_distance(const std::array<double, 2>& a, const std::array<double, 2>& b, double px, double py) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((px - a[0]) * dx + (py - a[1]) * dy) / len2, 0.0, 1.0) : 0.0;
  const double ex = a[0] + t * dx - px, ey = a[1] + t * dy - py;
  return std::sqrt(ex * ex + ey * ey);
}

// For every texel, the triangle whose affine interpolation fills it: its own, or for an uncovered texel within
// kChartExtension texels of a triangle the nearest triangle's (distance from the texel centre, in texels); -1
// elsewhere.
std::vector<int32_t> filling_faces(const data::UvRaster& raster, const io::TriMesh& mesh) {
  const int64_t R = raster.width;
  const double k = static_cast<double>(kChartExtension);
  std::vector<int32_t> out(raster.face);
  std::vector<double> best(out.size(), std::numeric_limits<double>::infinity());
  for (int64_t f = 0; f < mesh.num_faces(); ++f) {
    std::array<std::array<double, 2>, 3> t;
    for (int c = 0; c < 3; ++c)
      t[static_cast<size_t>(c)] = texel_xy(mesh.uvs[static_cast<size_t>(mesh.face_uvs[static_cast<size_t>(f)][c])], R);
    const double x0 = std::min({t[0][0], t[1][0], t[2][0]}) - k, x1 = std::max({t[0][0], t[1][0], t[2][0]}) + k;
    const double y0 = std::min({t[0][1], t[1][1], t[2][1]}) - k, y1 = std::max({t[0][1], t[1][1], t[2][1]}) + k;
    const int64_t c0 = std::max<int64_t>(0, static_cast<int64_t>(std::floor(x0 - 0.5)));
    const int64_t c1 = std::min<int64_t>(R - 1, static_cast<int64_t>(std::ceil(x1 - 0.5)));
    const int64_t r0 = std::max<int64_t>(0, static_cast<int64_t>(std::floor(y0 - 0.5)));
    const int64_t r1 = std::min<int64_t>(R - 1, static_cast<int64_t>(std::ceil(y1 - 0.5)));
    for (int64_t r = r0; r <= r1; ++r)
      for (int64_t c = c0; c <= c1; ++c) {
        const size_t i = static_cast<size_t>(r * R + c);
        if (raster.face[i] >= 0) continue;
        const double px = c + 0.5, py = r + 0.5;
        const double d = std::min({segment_distance(t[0], t[1], px, py), segment_distance(t[1], t[2], px, py),
                                   segment_distance(t[2], t[0], px, py)});
        if (d <= k && d < best[i]) {
          best[i] = d;
          out[i] = static_cast<int32_t>(f);
        }
      }
  }
  return out;
}

}  // namespace

PositionEncoding fit_position_encoding(const Tensor& vertices) {
  HF_CHECK(vertices.dim() == 3 && vertices.size(2) == 3 && vertices.size(0) > 0,
           "fit_position_encoding: vertices should be [N, V, 3], got ", vertices.describe());
  const std::vector<float> v = vertices.contiguous_copy().to_vector<float>();
  const size_t n = v.size() / 3;
  PositionEncoding e;
  for (int a = 0; a < 3; ++a) {
    double s = 0;
    for (size_t i = 0; i < n; ++i) s += v[i * 3 + a];
    e.mean[static_cast<size_t>(a)] = static_cast<float>(s / static_cast<double>(n));
  }
  double far = 0;
  for (size_t i = 0; i < n; ++i)
    for (size_t a = 0; a < 3; ++a) far = std::max(far, std::abs(static_cast<double>(v[i * 3 + a]) - e.mean[a]));
  e.scale = far > 0 ? static_cast<float>(far) : 1.f;
  return e;
}

Tensor position_maps(const io::TriMesh& mesh, const Tensor& vertices, const PositionEncoding& enc, int64_t res) {
  HF_CHECK(vertices.dim() == 3 && vertices.size(1) == mesh.num_vertices() && vertices.size(2) == 3,
           "position_maps: vertices should be [N, ", mesh.num_vertices(), ", 3], got ", vertices.describe());
  const data::UvRaster raster = data::rasterize_uv(mesh, res, res);
  const std::vector<int32_t> fill = filling_faces(raster, mesh);
  // Per texel: the filling triangle's corner weights at the texel centre (beyond it when extended).
  std::vector<std::array<double, 3>> weight(fill.size(), {0, 0, 0});
  for (int64_t r = 0; r < res; ++r)
    for (int64_t c = 0; c < res; ++c) {
      const size_t t = static_cast<size_t>(r * res + c);
      const int32_t f = fill[t];
      if (f < 0) continue;
      std::array<std::array<double, 2>, 3> tri;
      for (int k = 0; k < 3; ++k)
        tri[static_cast<size_t>(k)] =
            texel_xy(mesh.uvs[static_cast<size_t>(mesh.face_uvs[static_cast<size_t>(f)][k])], res);
      if (!barycentric(tri, c + 0.5, r + 0.5, weight[t])) weight[t] = {1.0 / 3, 1.0 / 3, 1.0 / 3};
    }
  const int64_t N = vertices.size(0), V = mesh.num_vertices(), P = res * res;
  const std::vector<float> v = vertices.contiguous_copy().to_vector<float>();
  std::vector<float> out(static_cast<size_t>(N * 3 * P), 0.f);
  for (int64_t s = 0; s < N; ++s)
    for (int64_t t = 0; t < P; ++t) {
      const int32_t f = fill[static_cast<size_t>(t)];
      if (f < 0) continue;
      const auto& tri = mesh.faces[static_cast<size_t>(f)];
      const auto& w = weight[static_cast<size_t>(t)];
      for (int64_t a = 0; a < 3; ++a) {
        double x = 0;
        for (int k = 0; k < 3; ++k) x += w[static_cast<size_t>(k)] * v[static_cast<size_t>((s * V + tri[k]) * 3 + a)];
        out[static_cast<size_t>((s * 3 + a) * P + t)] =
            static_cast<float>((x - enc.mean[static_cast<size_t>(a)]) / enc.scale);
      }
    }
  return Tensor::from_vector<float>(out, {N, 3, res, res});
}

Tensor read_vertices(const Tensor& map, const io::TriMesh& mesh, const PositionEncoding& enc) {
  HF_CHECK(map.dim() == 3 && map.size(0) == 3 && map.size(1) == map.size(2) && map.size(1) >= 2,
           "read_vertices: the position map should be [3, R, R] with R >= 2, got ", map.describe());
  HF_CHECK(mesh.has_uvs(), "read_vertices: the template has no UVs");
  const int64_t R = map.size(1), V = mesh.num_vertices();
  const std::vector<float> m = map.contiguous_copy().to_vector<float>();
  // The distinct UVs of each vertex (its seam duplicates).
  std::vector<std::vector<int32_t>> uvs_of(static_cast<size_t>(V));
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      auto& list = uvs_of[static_cast<size_t>(mesh.faces[f][k])];
      const int32_t uv = mesh.face_uvs[f][k];
      if (std::find(list.begin(), list.end(), uv) == list.end()) list.push_back(uv);
    }
  std::vector<float> out(static_cast<size_t>(V * 3), 0.f);
  for (int64_t i = 0; i < V; ++i) {
    const auto& list = uvs_of[static_cast<size_t>(i)];
    HF_CHECK(!list.empty(), "read_vertices: template vertex ", i, " is in no triangle, so it has no UV");
    std::array<double, 3> sum{0, 0, 0};
    for (int32_t uv : list) {
      const auto xy = texel_xy(mesh.uvs[static_cast<size_t>(uv)], R);
      const double x = xy[0] - 0.5, y = xy[1] - 0.5;  // in texel-centre units
      const int64_t x0 = std::clamp<int64_t>(static_cast<int64_t>(std::floor(x)), 0, R - 2);
      const int64_t y0 = std::clamp<int64_t>(static_cast<int64_t>(std::floor(y)), 0, R - 2);
      const double fx = x - static_cast<double>(x0), fy = y - static_cast<double>(y0);  // outside [0, 1] at the border
      for (size_t a = 0; a < 3; ++a) {
        const float* p = m.data() + static_cast<int64_t>(a) * R * R;
        const double top = (1 - fx) * p[y0 * R + x0] + fx * p[y0 * R + x0 + 1];
        const double bottom = (1 - fx) * p[(y0 + 1) * R + x0] + fx * p[(y0 + 1) * R + x0 + 1];
        sum[a] += (1 - fy) * top + fy * bottom;
      }
    }
    for (size_t a = 0; a < 3; ++a)
      out[static_cast<size_t>(i) * 3 + a] =
          static_cast<float>(sum[a] / static_cast<double>(list.size()) * enc.scale + enc.mean[a]);
  }
  return Tensor::from_vector<float>(out, {V, 3});
}

}  // namespace hf::uv_baseline
