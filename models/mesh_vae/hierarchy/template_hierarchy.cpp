// The hierarchy of a head template and of each of its part sub-meshes (Aliari et al. 2023, spec §2.2: one encoder
// per part, on the faces whose three vertices all lie in the part), with the HDF5 cache.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>

#include "datasets/template/head_template.h"
#include "framework/core/error.h"
#include "models/mesh_vae/hierarchy/hierarchy_cache.h"
#include "models/mesh_vae/hierarchy/mesh_hierarchy.h"
#include "models/mesh_vae/hierarchy/qslim_decimate.h"

namespace hf::mesh_vae {

io::TriMesh part_submesh(const data::HeadTemplate& tmpl, int32_t part, std::vector<int64_t>& vertices) {
  const auto& names = data::part_names();
  HF_CHECK(part >= 0 && part < static_cast<int32_t>(names.size()), "part_submesh: part index ", part,
           " outside [0, ", names.size(), ")");
  const int64_t nv = tmpl.num_vertices();
  HF_CHECK(static_cast<int64_t>(tmpl.vertex_part.size()) == nv, "template '", tmpl.name, "': vertex_part has ",
           tmpl.vertex_part.size(), " labels for ", nv, " vertices");
  std::vector<int32_t> local(nv, -1);
  std::vector<std::array<int32_t, 3>> faces;
  int64_t labelled = 0;
  for (int64_t v = 0; v < nv; ++v) labelled += tmpl.vertex_part[v] == part;
  for (const auto& f : tmpl.mesh.faces)
    if (tmpl.vertex_part[f[0]] == part && tmpl.vertex_part[f[1]] == part && tmpl.vertex_part[f[2]] == part) {
      faces.push_back(f);
      for (int32_t v : f) local[v] = 0;
    }
  HF_CHECK(!faces.empty(), "template '", tmpl.name, "', part '", names[part], "': no face has all three vertices in ",
           "the part (", labelled, " vertices carry its label), so it has no sub-mesh to encode");
  vertices.clear();
  io::TriMesh sub;
  for (int64_t v = 0; v < nv; ++v) {
    if (local[v] < 0) continue;
    local[v] = static_cast<int32_t>(vertices.size());  // increasing template order
    vertices.push_back(v);
    sub.positions.push_back(tmpl.mesh.positions[v]);
  }
  for (auto f : faces) {
    for (int32_t& v : f) v = local[v];
    sub.faces.push_back(f);
  }
  return sub;
}

namespace {

std::vector<std::array<double, 3>> doubles(const std::vector<std::array<float, 3>>& p) {
  std::vector<std::array<double, 3>> out(p.size());
  for (size_t i = 0; i < p.size(); ++i) out[i] = {p[i][0], p[i][1], p[i][2]};
  return out;
}

// The mirror map of the template and of each part's sub-mesh (empty: none); `why` says what is not symmetric.
struct Mirrors {
  std::vector<int32_t> full;
  std::vector<std::vector<int32_t>> parts;
};
std::optional<Mirrors> template_mirrors(const data::HeadTemplate& tmpl, std::string& why) {
  float extent = 0;
  for (const auto& p : tmpl.mesh.positions)
    for (float x : p) extent = std::max(extent, std::abs(x));
  std::optional<std::vector<int32_t>> m = mirror_vertices(tmpl.mesh.positions, 1e-5 * std::max(extent, 1.f));
  if (!m) return why = "some vertex has no mirror image in x", std::nullopt;
  Mirrors out;
  out.full = std::move(*m);
  why = mirror_problem(doubles(tmpl.mesh.positions), tmpl.mesh.faces, out.full);
  if (!why.empty()) return std::nullopt;
  for (size_t p = 0; p < data::part_names().size(); ++p) {
    std::vector<int64_t> vertices;
    const io::TriMesh sub = part_submesh(tmpl, static_cast<int32_t>(p), vertices);
    std::vector<int32_t> local(tmpl.mesh.positions.size(), -1), pm(vertices.size());
    for (size_t i = 0; i < vertices.size(); ++i) local[vertices[i]] = static_cast<int32_t>(i);
    for (size_t i = 0; i < vertices.size(); ++i) pm[i] = local[out.full[vertices[i]]];
    if (std::count(pm.begin(), pm.end(), -1) > 0)
      return why = "part '" + data::part_names()[p] + "' is not its own mirror image", std::nullopt;
    why = mirror_problem(doubles(sub.positions), sub.faces, pm);
    if (!why.empty()) return why = "part '" + data::part_names()[p] + "': " + why, std::nullopt;
    out.parts.push_back(std::move(pm));
  }
  return out;
}

TemplateHierarchy build_uncached(const data::HeadTemplate& tmpl, const std::vector<int64_t>& full_factors,
                                 const std::vector<int64_t>& part_factors, const std::optional<Mirrors>& mirrors) {
  TemplateHierarchy h;
  h.template_hash = data::template_hash(tmpl);
  h.full_factors = full_factors;
  h.part_factors = part_factors;
  h.mirrored = mirrors.has_value();
  io::TriMesh full;  // positions and faces only: UVs play no part in the hierarchy
  full.positions = tmpl.mesh.positions;
  full.faces = tmpl.mesh.faces;
  h.full = build_hierarchy(full, full_factors, "template '" + tmpl.name + "'", mirrors ? mirrors->full : std::vector<int32_t>{});
  const auto& names = data::part_names();
  for (size_t p = 0; p < names.size(); ++p) {
    PartMesh pm;
    pm.name = names[p];
    const io::TriMesh sub = part_submesh(tmpl, static_cast<int32_t>(p), pm.vertices);
    pm.hierarchy = build_hierarchy(sub, part_factors,
                                   "template '" + tmpl.name + "', part '" + names[p] + "' (" +
                                       std::to_string(sub.num_vertices()) + " vertices)",
                                   mirrors ? mirrors->parts[p] : std::vector<int32_t>{});
    h.parts.push_back(std::move(pm));
  }
  return h;
}

}  // namespace

TemplateHierarchy build_template_hierarchy(const data::HeadTemplate& tmpl, const std::vector<int64_t>& full_factors,
                                           const std::vector<int64_t>& part_factors,
                                           const std::filesystem::path& cache_file, MirrorHierarchy mirror) {
  std::optional<Mirrors> mirrors;
  if (mirror != MirrorHierarchy::off) {
    std::string why;
    mirrors = template_mirrors(tmpl, why);
    HF_CHECK(mirrors || mirror == MirrorHierarchy::automatic, "template '", tmpl.name,
             "': mirror_hierarchy is on, but the template is not mirror-symmetric about x = 0: ", why);
  }
  if (cache_file.empty()) return build_uncached(tmpl, full_factors, part_factors, mirrors);
  const std::string hash = data::template_hash(tmpl);
  std::string warning;
  if (std::filesystem::exists(cache_file)) {
    try {
      std::string why_not;
      std::optional<TemplateHierarchy> cached =
          read_hierarchy_cache(cache_file, hash, full_factors, part_factors, mirrors.has_value(), why_not);
      if (cached) {
        HF_CHECK(cached->full.num_vertices[0] == tmpl.num_vertices(), cache_file.string(), ": level 0 has ",
                 cached->full.num_vertices[0], " vertices, the template ", tmpl.num_vertices());
        for (size_t p = 0; p < cached->parts.size(); ++p) {
          std::vector<int64_t> vertices;
          part_submesh(tmpl, static_cast<int32_t>(p), vertices);
          HF_CHECK(vertices == cached->parts[p].vertices, cache_file.string(), ": part '", cached->parts[p].name,
                   "' lists other vertices than the template's sub-mesh");
        }
        cached->from_cache = true;
        return std::move(*cached);
      }
      // keyed differently: an expected rebuild, not a warning
    } catch (const Error& e) {
      warning = std::string("rebuilding the unusable mesh-hierarchy cache: ") + e.what();
      std::cerr << "warning: " << warning << "\n";
    }
  }
  TemplateHierarchy h = build_uncached(tmpl, full_factors, part_factors, mirrors);
  if (cache_file.has_parent_path()) std::filesystem::create_directories(cache_file.parent_path());
  write_hierarchy_cache(cache_file, h);
  h.cache_warning = warning;
  return h;
}

}  // namespace hf::mesh_vae
