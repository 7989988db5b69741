// The COMA mesh hierarchy of one mesh (Ranjan et al. 2018; spec §2.1): per level, QSlim decimation onto existing
// vertices, the 0/1 down-sampling matrix, the barycentric up-sampling matrix and the Chebyshev-scaled Laplacian.
#include "models/mesh_vae/hierarchy/mesh_hierarchy.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "framework/core/error.h"
#include "models/mesh_vae/hierarchy/barycentric_upsampling.h"
#include "models/mesh_vae/hierarchy/qslim_decimate.h"

namespace hf::mesh_vae {

SparseMatrixPtr chebyshev_laplacian(int64_t num_vertices, const std::vector<std::array<int32_t, 3>>& faces) {
  std::vector<std::pair<int64_t, int64_t>> edges;
  edges.reserve(3 * faces.size());
  for (size_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int64_t i = faces[f][k], j = faces[f][(k + 1) % 3];
      HF_CHECK(i >= 0 && i < num_vertices && j >= 0 && j < num_vertices, "chebyshev_laplacian: face ", f,
               " has a vertex index outside [0, ", num_vertices, ")");
      if (i != j) edges.emplace_back(std::min(i, j), std::max(i, j));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<double> degree(num_vertices, 0.0);
  for (const auto& [i, j] : edges) {
    degree[i] += 1;
    degree[j] += 1;
  }
  // L~ = L - I = -D^-1/2 A D^-1/2 (lambda_max = 2); an isolated vertex has an empty row (its T_k x vanish for k > 0)
  std::vector<int64_t> r, c;
  std::vector<double> v;
  r.reserve(2 * edges.size());
  c.reserve(2 * edges.size());
  v.reserve(2 * edges.size());
  for (const auto& [i, j] : edges) {
    const double w = -1.0 / std::sqrt(degree[i] * degree[j]);
    r.push_back(i), c.push_back(j), v.push_back(w);
    r.push_back(j), c.push_back(i), v.push_back(w);
  }
  return SparseMatrix::from_triplets(num_vertices, num_vertices, r, c, v);
}

SparseMatrixPtr selection_matrix(int64_t fine_vertices, const std::vector<int64_t>& kept) {
  std::vector<int64_t> rows(kept.size());
  for (size_t i = 0; i < rows.size(); ++i) rows[i] = static_cast<int64_t>(i);
  return SparseMatrix::from_triplets(static_cast<int64_t>(kept.size()), fine_vertices, rows, kept,
                                     std::vector<double>(kept.size(), 1.0));
}

std::optional<std::vector<int32_t>> mirror_vertices(const std::vector<std::array<float, 3>>& positions,
                                                    double tolerance) {
  // Cells of size `tolerance`: a vertex's mirror point is searched in the 27 cells around it.
  auto cell = [&](double x) { return static_cast<int64_t>(std::floor(x / tolerance)); };
  std::map<std::array<int64_t, 3>, std::vector<int32_t>> grid;
  for (size_t v = 0; v < positions.size(); ++v)
    grid[{cell(positions[v][0]), cell(positions[v][1]), cell(positions[v][2])}].push_back(static_cast<int32_t>(v));
  std::vector<int32_t> mirror(positions.size(), -1);
  for (size_t v = 0; v < positions.size(); ++v) {
    const std::array<double, 3> q{-positions[v][0], positions[v][1], positions[v][2]};
    double best = tolerance * tolerance;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({cell(q[0]) + dx, cell(q[1]) + dy, cell(q[2]) + dz});
          if (it == grid.end()) continue;
          for (int32_t w : it->second) {
            double d = 0;
            for (int k = 0; k < 3; ++k) d += (positions[w][k] - q[k]) * (positions[w][k] - q[k]);
            if (d <= best) best = d, mirror[v] = w;
          }
        }
    if (mirror[v] < 0) return std::nullopt;
  }
  for (size_t v = 0; v < mirror.size(); ++v)
    if (mirror[mirror[v]] != static_cast<int32_t>(v)) return std::nullopt;
  return mirror;
}

MirrorHierarchy parse_mirror_hierarchy(const std::string& value) {
  if (value == "off") return MirrorHierarchy::off;
  if (value == "on") return MirrorHierarchy::on;
  HF_CHECK(value == "auto", "mirror_hierarchy is '", value, "', expected off, on or auto");
  return MirrorHierarchy::automatic;
}

MeshHierarchy build_hierarchy(const io::TriMesh& mesh, const std::vector<int64_t>& factors, const std::string& what,
                              const std::vector<int32_t>& mirror_map) {
  HF_CHECK(mesh.num_faces() > 0, what, ": a mesh hierarchy needs faces (the mesh has ", mesh.num_vertices(),
           " vertices and none)");
  for (size_t l = 0; l < factors.size(); ++l)
    HF_CHECK(factors[l] >= 1, what, ": down-sampling factor ", l, " is ", factors[l], " (must be >= 1)");

  std::vector<std::array<double, 3>> positions(mesh.positions.size());
  for (size_t i = 0; i < positions.size(); ++i)
    for (int k = 0; k < 3; ++k) positions[i][k] = mesh.positions[i][k];

  std::vector<int32_t> mirror = mirror_map;  // this level's
  HF_CHECK(mirror.empty() || static_cast<int64_t>(mirror.size()) == mesh.num_vertices(), what, ": the mirror map has ",
           mirror.size(), " entries for ", mesh.num_vertices(), " vertices");
  MeshHierarchy h;
  h.num_vertices.push_back(mesh.num_vertices());
  h.faces.push_back(mesh.faces);
  h.laplacians.push_back(chebyshev_laplacian(mesh.num_vertices(), mesh.faces));
  for (size_t l = 0; l < factors.size(); ++l) {
    const int64_t nv = h.num_vertices.back();
    const int64_t target = (nv + factors[l] - 1) / factors[l];
    const std::string level_what = what + ", level " + std::to_string(l + 1);
    HF_CHECK(target >= 3, level_what, ": ", nv, " vertices / factor ", factors[l], " leaves ", target,
             " (a level needs at least 3, one triangle); the mesh is too small for the factors");
    Decimation d = mirror.empty() ? qslim_decimate(positions, h.faces.back(), target, level_what)
                                  : qslim_decimate_mirrored(positions, h.faces.back(), mirror, target, level_what);
    const int64_t kept = static_cast<int64_t>(d.kept.size());

    h.down.push_back(selection_matrix(nv, d.kept));
    SparseMatrixPtr up = barycentric_upsampling(positions, d.kept, d.faces, level_what);
    if (!mirror.empty()) {
      // A midline vertex is as near a triangle on the left as its mirror on the right: take both halves' weights.
      std::vector<int32_t> coarse_of(static_cast<size_t>(nv), -1), coarse_mirror(static_cast<size_t>(kept));
      for (int64_t i = 0; i < kept; ++i) coarse_of[d.kept[i]] = static_cast<int32_t>(i);
      for (int64_t i = 0; i < kept; ++i) coarse_mirror[i] = coarse_of[mirror[d.kept[i]]];
      SparseMatrix::Triplets t = up->to_triplets();
      const size_t n = t.values.size();
      for (size_t e = 0; e < n; ++e) {
        t.values[e] *= 0.5;
        t.rows.push_back(mirror[t.rows[e]]);
        t.cols.push_back(coarse_mirror[t.cols[e]]);
        t.values.push_back(t.values[e]);
      }
      up = SparseMatrix::from_triplets(nv, kept, t.rows, t.cols, t.values);
      mirror = std::move(coarse_mirror);
    }
    h.up.push_back(std::move(up));

    std::vector<std::array<double, 3>> coarse(d.kept.size());
    for (size_t i = 0; i < coarse.size(); ++i) coarse[i] = positions[d.kept[i]];
    positions = std::move(coarse);
    h.num_vertices.push_back(kept);
    h.laplacians.push_back(chebyshev_laplacian(kept, d.faces));
    h.faces.push_back(std::move(d.faces));
    h.kept.push_back(std::move(d.kept));
  }
  return h;
}

}  // namespace hf::mesh_vae
