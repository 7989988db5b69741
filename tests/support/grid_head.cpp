#include "tests/support/grid_head.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "datasets/dataset/head_dataset.h"
#include "datasets/dataset/template_h5.h"
#include "framework/core/error.h"
#include "framework/core/rng.h"
#include "framework/io/hdf5/h5file.h"

namespace hf::test {

namespace {

std::vector<std::array<int32_t, 3>> grid_faces(int64_t nx, int64_t ny) {
  std::vector<std::array<int32_t, 3>> f;
  for (int64_t j = 0; j + 1 < ny; ++j)
    for (int64_t i = 0; i + 1 < nx; ++i) {
      const auto a = static_cast<int32_t>(j * nx + i), b = a + 1, c = static_cast<int32_t>(a + nx), d = c + 1;
      f.push_back({a, b, d});
      f.push_back({a, d, c});
    }
  return f;
}

int64_t half(int64_t n) { return (n + 1) / 2; }

}  // namespace

SparseMatrixPtr grid_laplacian(int64_t n, const std::vector<std::array<int32_t, 3>>& faces) {
  std::vector<std::vector<int64_t>> nb(static_cast<size_t>(n));
  for (const auto& f : faces)
    for (int e = 0; e < 3; ++e) {
      const int64_t a = f[e], b = f[(e + 1) % 3];
      nb[a].push_back(b);
      nb[b].push_back(a);
    }
  std::vector<double> deg(static_cast<size_t>(n));
  for (int64_t v = 0; v < n; ++v) {
    std::sort(nb[v].begin(), nb[v].end());
    nb[v].erase(std::unique(nb[v].begin(), nb[v].end()), nb[v].end());
    deg[v] = static_cast<double>(nb[v].size());
  }
  std::vector<int64_t> r, c;
  std::vector<double> w;
  for (int64_t v = 0; v < n; ++v)
    for (int64_t u : nb[v]) {
      r.push_back(v);
      c.push_back(u);
      w.push_back(-1.0 / std::sqrt(deg[v] * deg[u]));
    }
  return SparseMatrix::from_triplets(n, n, r, c, w);
}

mesh_vae::MeshHierarchy grid_hierarchy(int64_t nx, int64_t ny, int64_t levels) {
  mesh_vae::MeshHierarchy h;
  int64_t cx = nx, cy = ny;
  for (int64_t l = 0; l <= levels; ++l) {
    h.num_vertices.push_back(cx * cy);
    h.faces.push_back(grid_faces(cx, cy));
    h.laplacians.push_back(grid_laplacian(cx * cy, h.faces.back()));
    if (l == levels) break;
    const int64_t hx = half(cx), hy = half(cy);
    std::vector<int64_t> dr, dc, ur, uc, kept;
    std::vector<double> dv, uv;
    for (int64_t j = 0; j < hy; ++j)
      for (int64_t i = 0; i < hx; ++i) {
        dr.push_back(j * hx + i);
        dc.push_back(2 * j * cx + 2 * i);
        dv.push_back(1.0);
        kept.push_back(2 * j * cx + 2 * i);
      }
    for (int64_t j = 0; j < cy; ++j)
      for (int64_t i = 0; i < cx; ++i) {
        // The kept neighbours: (i or i+-1 even) x (j or j+-1 even), averaged.
        std::vector<int64_t> xs{i / 2};
        if (i % 2 == 1 && i + 1 < cx) xs.push_back(i / 2 + 1);
        std::vector<int64_t> ys{j / 2};
        if (j % 2 == 1 && j + 1 < cy) ys.push_back(j / 2 + 1);
        const double wgt = 1.0 / static_cast<double>(xs.size() * ys.size());
        for (int64_t y : ys)
          for (int64_t x : xs) {
            ur.push_back(j * cx + i);
            uc.push_back(y * hx + x);
            uv.push_back(wgt);
          }
      }
    h.down.push_back(SparseMatrix::from_triplets(hx * hy, cx * cy, dr, dc, dv));
    h.up.push_back(SparseMatrix::from_triplets(cx * cy, hx * hy, ur, uc, uv));
    h.kept.push_back(kept);
    cx = hx;
    cy = hy;
  }
  return h;
}

namespace {
// Column and row blocks of the 8 parts.
int32_t part_of(int64_t i, int64_t j, int64_t nx, int64_t ny) {
  return static_cast<int32_t>((j * 2 / ny) * 4 + (i * 4 / nx));
}
}  // namespace

data::HeadTemplate grid_template(int64_t nx, int64_t ny) {
  HF_CHECK(nx >= 8 && ny >= 4, "grid_template: needs nx >= 8 and ny >= 4");
  data::HeadTemplate t;
  t.name = "grid";
  for (int64_t j = 0; j < ny; ++j)
    for (int64_t i = 0; i < nx; ++i) {
      t.mesh.positions.push_back({static_cast<float>(i), static_cast<float>(j), 0.f});
      t.mesh.uvs.push_back({static_cast<float>(i) / static_cast<float>(nx - 1),
                            static_cast<float>(j) / static_cast<float>(ny - 1)});
      t.vertex_part.push_back(part_of(i, j, nx, ny));
    }
  t.mesh.faces = grid_faces(nx, ny);
  t.mesh.face_uvs = t.mesh.faces;
  t.masks = Tensor::zeros({static_cast<int64_t>(data::mask_names().size()), 8, 8}, DType::u8);
  t.attribution = "test grid";
  return t;
}

mesh_vae::TemplateHierarchy grid_template_hierarchy(int64_t nx, int64_t ny, int64_t levels) {
  mesh_vae::TemplateHierarchy th;
  const data::HeadTemplate t = grid_template(nx, ny);
  th.template_hash = data::template_hash(t);
  th.full = grid_hierarchy(nx, ny, levels);
  for (size_t p = 0; p < data::part_names().size(); ++p) {
    mesh_vae::PartMesh pm;
    pm.name = data::part_names()[p];
    int64_t i0 = nx, i1 = -1, j0 = ny, j1 = -1;
    for (int64_t j = 0; j < ny; ++j)
      for (int64_t i = 0; i < nx; ++i)
        if (t.vertex_part[static_cast<size_t>(j * nx + i)] == static_cast<int32_t>(p)) {
          pm.vertices.push_back(j * nx + i);
          i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j);
        }
    pm.hierarchy = grid_hierarchy(i1 - i0 + 1, j1 - j0 + 1, levels);
    th.parts.push_back(pm);
  }
  return th;
}

Tensor grid_subjects(const data::HeadTemplate& t, int64_t S, uint64_t seed, std::vector<int64_t>* gender,
                     std::vector<int64_t>* age) {
  Generator g(seed, 5);
  const int64_t V = t.num_vertices();
  Tensor v = Tensor::empty({S, V, 3});
  float* p = v.data<float>();
  for (int64_t s = 0; s < S; ++s) {
    const int64_t gv = static_cast<int64_t>(g.below(2)), av = static_cast<int64_t>(g.below(2));
    if (gender) gender->push_back(gv);
    if (age) age->push_back(av);
    double amp[8];
    for (double& a : amp) a = 0.5 * g.normal();
    const double width = 1.0 + 0.04 * g.normal() + (gv ? 0.05 : -0.05);
    for (int64_t i = 0; i < V; ++i) {
      const auto& x = t.mesh.positions[static_cast<size_t>(i)];
      const int32_t part = t.vertex_part[static_cast<size_t>(i)];
      const double bump = std::sin(0.7 * x[0]) * std::cos(0.9 * x[1]);
      p[(s * V + i) * 3 + 0] = static_cast<float>(x[0] * width);
      p[(s * V + i) * 3 + 1] = x[1];
      p[(s * V + i) * 3 + 2] = static_cast<float>(amp[part] * bump + (av ? 0.3 : -0.3) * std::cos(0.3 * x[0]));
    }
  }
  return v;
}

void write_grid_dataset(const std::filesystem::path& file, int64_t nx, int64_t ny, int64_t S, uint64_t seed,
                        int64_t test_every, const GridExtra& extra) {
  const data::HeadTemplate t = grid_template(nx, ny);
  std::vector<int64_t> gender, age;
  const Tensor v = grid_subjects(t, S, seed, &gender, &age);
  std::vector<std::string> ids;
  std::vector<uint8_t> split;
  for (int64_t s = 0; s < S; ++s) {
    std::string id = "s";  // not "s" + to_string: GCC 12 warns falsely (-Wrestrict) on that form
    id += std::to_string(s);
    ids.push_back(id);
    split.push_back(test_every > 0 && s % test_every == test_every - 1 ? 1 : 0);
  }
  io::write_hdf5_atomically(file, [&](io::H5File& f) {
    f.set_attr("/", "format", data::kDatasetFormat);
    f.set_attr("/", "version", data::kDatasetVersion);
    f.set_attr("/", "synthetic", int64_t{1});
    data::write_template_h5(f, "/template", t);
    f.write("/vertices", v);
    f.write_strings("/ids", ids);
    f.write("/split", Tensor::from_vector<uint8_t>(split, {S}));
    f.write("/labels/gender", Tensor::from_vector<int64_t>(gender, {S}), io::H5File::Stored::int32);
    f.set_attr("/labels/gender", "classes", std::vector<std::string>{"female", "male"});
    f.write("/labels/age", Tensor::from_vector<int64_t>(age, {S}), io::H5File::Stored::int32);
    f.set_attr("/labels/age", "classes", std::vector<std::string>{"young", "old"});
    if (extra) extra(f, gender, age);
  });
}

}  // namespace hf::test
