// Template measurements (issue 5 "Built-in template" properties; see template_checks.h). The UV overlap test is the
// separating-axis theorem for convex polygons (Gottschalk, Lin & Manocha, OBBTree, 1996, in 2D).
#include "datasets/template/template_checks.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include "datasets/template/uv_raster.h"
#include "framework/core/error.h"

namespace hf::data {

namespace {

inline uint64_t edge_key(int32_t a, int32_t b) {
  const uint32_t lo = static_cast<uint32_t>(std::min(a, b)), hi = static_cast<uint32_t>(std::max(a, b));
  return (static_cast<uint64_t>(lo) << 32) | hi;
}

struct EdgeUse {
  int32_t count = 0;
  int32_t forward = 0;  // uses as lo -> hi
};

std::unordered_map<uint64_t, EdgeUse> edge_uses(const io::TriMesh& mesh) {
  std::unordered_map<uint64_t, EdgeUse> e;
  e.reserve(static_cast<size_t>(mesh.num_faces() * 2));
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = f[k], b = f[(k + 1) % 3];
      if (a == b) continue;
      EdgeUse& u = e[edge_key(a, b)];
      ++u.count;
      if (a < b) ++u.forward;
    }
  return e;
}

// Union-find for small per-vertex link graphs.
int32_t find_root(std::vector<int32_t>& parent, int32_t x) {
  while (parent[static_cast<size_t>(x)] != x) x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
  return x;
}

}  // namespace

std::vector<std::vector<int32_t>> boundary_loop_vertices(const io::TriMesh& mesh) {
  const auto uses = edge_uses(mesh);
  // Boundary half-edges a -> b (the direction the single face traverses), indexed by start vertex.
  std::unordered_multimap<int32_t, int32_t> next;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = f[k], b = f[(k + 1) % 3];
      if (a != b && uses.at(edge_key(a, b)).count == 1) next.emplace(a, b);
    }
  std::vector<std::vector<int32_t>> loops;
  while (!next.empty()) {
    auto it = next.begin();
    const int32_t start = it->first;
    std::vector<int32_t> loop{start};
    int32_t cur = it->second;
    next.erase(it);
    while (cur != start) {
      loop.push_back(cur);
      auto nx = next.find(cur);
      if (nx == next.end()) break;  // an open chain (only at non-manifold vertices)
      cur = nx->second;
      next.erase(nx);
    }
    loops.push_back(std::move(loop));
  }
  std::sort(loops.begin(), loops.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a < b;
  });
  return loops;
}

MeshTopologyReport check_topology(const io::TriMesh& mesh) {
  io::validate_mesh(mesh, "template check");
  MeshTopologyReport r;
  r.faces = mesh.num_faces();
  const auto uses = edge_uses(mesh);
  r.edges = static_cast<int64_t>(uses.size());
  for (const auto& [k, u] : uses) {
    if (u.count > 2) ++r.non_manifold_edges;
    if (u.count == 2 && u.forward != 1) ++r.misoriented_edges;
  }
  std::vector<int32_t> used(static_cast<size_t>(mesh.num_vertices()), 0);
  for (const auto& f : mesh.faces) {
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) ++r.degenerate_faces;
    for (int k = 0; k < 3; ++k) used[static_cast<size_t>(f[k])] = 1;
  }
  r.unused_vertices = std::count(used.begin(), used.end(), 0);
  r.vertices = mesh.num_vertices() - r.unused_vertices;
  r.euler_characteristic = r.vertices - r.edges + r.faces;
  // Vertex fans: the link edges (opposite edges of the faces around v) must form one connected path or cycle.
  std::vector<std::vector<std::array<int32_t, 2>>> link(static_cast<size_t>(mesh.num_vertices()));
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) link[static_cast<size_t>(f[k])].push_back({f[(k + 1) % 3], f[(k + 2) % 3]});
  for (const auto& l : link) {
    if (l.empty()) continue;
    std::vector<int32_t> ids;
    for (const auto& e : l) ids.insert(ids.end(), e.begin(), e.end());
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    std::vector<int32_t> parent(ids.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto idx = [&](int32_t v) { return static_cast<int32_t>(std::lower_bound(ids.begin(), ids.end(), v) - ids.begin()); };
    for (const auto& e : l) parent[static_cast<size_t>(find_root(parent, idx(e[0])))] = find_root(parent, idx(e[1]));
    int64_t roots = 0;
    for (size_t i = 0; i < ids.size(); ++i) roots += find_root(parent, static_cast<int32_t>(i)) == static_cast<int32_t>(i);
    if (roots != 1) ++r.non_manifold_vertices;
  }
  for (const auto& loop : boundary_loop_vertices(mesh)) r.boundary_loops.push_back(static_cast<int64_t>(loop.size()));
  return r;
}

namespace {

struct Tri2 {
  double x[3], y[3];
};

// Interiors overlap: no edge normal of either triangle separates their projections by more than a rounding margin.
bool triangles_overlap(const Tri2& a, const Tri2& b, double eps) {
  const Tri2* t[2] = {&a, &b};
  for (int s = 0; s < 2; ++s)
    for (int k = 0; k < 3; ++k) {
      const Tri2& e = *t[s];
      const double nx = -(e.y[(k + 1) % 3] - e.y[k]), ny = e.x[(k + 1) % 3] - e.x[k];
      const double nl = std::hypot(nx, ny);
      if (nl == 0) continue;
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (int q = 0; q < 3; ++q) {
        const double pa = (a.x[q] * nx + a.y[q] * ny) / nl, pb = (b.x[q] * nx + b.y[q] * ny) / nl;
        amin = std::min(amin, pa), amax = std::max(amax, pa), bmin = std::min(bmin, pb), bmax = std::max(bmax, pb);
      }
      if (amax <= bmin + eps || bmax <= amin + eps) return false;
    }
  return true;
}

}  // namespace

UvReport check_uvs(const io::TriMesh& mesh, int64_t raster_resolution) {
  UvReport r;
  r.has_uvs = mesh.has_uvs();
  if (!r.has_uvs) return r;
  io::validate_mesh(mesh, "template check");
  r.u_min = r.v_min = 1e30f;
  r.u_max = r.v_max = -1e30f;
  for (const auto& uv : mesh.uvs) {
    r.u_min = std::min(r.u_min, uv[0]), r.u_max = std::max(r.u_max, uv[0]);
    r.v_min = std::min(r.v_min, uv[1]), r.v_max = std::max(r.v_max, uv[1]);
    if (!(uv[0] >= 0.f && uv[0] <= 1.f && uv[1] >= 0.f && uv[1] <= 1.f)) ++r.uvs_outside_unit_square;
  }
  const int64_t F = mesh.num_faces();
  std::vector<Tri2> tri(static_cast<size_t>(F));
  std::vector<double> uv_area(static_cast<size_t>(F)), xyz_area(static_cast<size_t>(F));
  double uv_total = 0, xyz_total = 0;
  std::vector<double> aniso;
  aniso.reserve(static_cast<size_t>(F));
  for (int64_t f = 0; f < F; ++f) {
    Tri2& t = tri[static_cast<size_t>(f)];
    for (int k = 0; k < 3; ++k) {
      const auto& uv = mesh.uvs[static_cast<size_t>(mesh.face_uvs[static_cast<size_t>(f)][k])];
      t.x[k] = uv[0], t.y[k] = uv[1];
    }
    const double ux = t.x[1] - t.x[0], uy = t.y[1] - t.y[0], vx = t.x[2] - t.x[0], vy = t.y[2] - t.y[0];
    uv_area[static_cast<size_t>(f)] = 0.5 * std::abs(ux * vy - uy * vx);
    const auto& fc = mesh.faces[static_cast<size_t>(f)];
    const auto& p0 = mesh.positions[static_cast<size_t>(fc[0])];
    const auto& p1 = mesh.positions[static_cast<size_t>(fc[1])];
    const auto& p2 = mesh.positions[static_cast<size_t>(fc[2])];
    const double e1[3] = {double(p1[0]) - p0[0], double(p1[1]) - p0[1], double(p1[2]) - p0[2]};
    const double e2[3] = {double(p2[0]) - p0[0], double(p2[1]) - p0[1], double(p2[2]) - p0[2]};
    const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2], cz = e1[0] * e2[1] - e1[1] * e2[0];
    const double area2 = std::sqrt(cx * cx + cy * cy + cz * cz);
    xyz_area[static_cast<size_t>(f)] = 0.5 * area2;
    uv_total += uv_area[static_cast<size_t>(f)];
    xyz_total += xyz_area[static_cast<size_t>(f)];
    if (uv_area[static_cast<size_t>(f)] == 0) ++r.zero_area_faces;
    // Singular values of the map from the triangle's own 2D frame to UV.
    const double l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    if (l1 > 0 && area2 > 0 && uv_area[static_cast<size_t>(f)] > 0) {
      const double a = l1, bx = (e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]) / l1, by = area2 / l1;
      // J * [a bx; 0 by] = [u v]  ->  J = [u v] * inv([a bx; 0 by])
      const double j11 = ux / a, j21 = uy / a, j12 = (vx - j11 * bx) / by, j22 = (vy - j21 * bx) / by;
      const double tr = j11 * j11 + j12 * j12 + j21 * j21 + j22 * j22, det = std::abs(j11 * j22 - j12 * j21);
      const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det * det));
      const double s1 = std::sqrt(tr / 2 + disc), s2 = std::sqrt(std::max(tr / 2 - disc, 0.0));
      if (s2 > 0) aniso.push_back(s1 / s2);
    }
  }
  r.area_ratio_min = 1e300;
  r.area_ratio_max = 0;
  for (int64_t f = 0; f < F; ++f) {
    if (xyz_area[static_cast<size_t>(f)] <= 0 || uv_total <= 0) continue;
    const double ratio = (uv_area[static_cast<size_t>(f)] / uv_total) / (xyz_area[static_cast<size_t>(f)] / xyz_total);
    r.area_ratio_min = std::min(r.area_ratio_min, ratio), r.area_ratio_max = std::max(r.area_ratio_max, ratio);
  }
  if (r.area_ratio_min > r.area_ratio_max) r.area_ratio_min = 0;
  if (!aniso.empty()) {
    std::sort(aniso.begin(), aniso.end());
    r.anisotropy_max = aniso.back();
    r.anisotropy_p95 = aniso[static_cast<size_t>(0.95 * static_cast<double>(aniso.size() - 1))];
  }
  // Exact overlaps: bin the UV bounding boxes in a grid; test each pair once, in the cell holding the lower corner of
  // the intersection of their boxes.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& t : tri)
    for (int k = 0; k < 3; ++k) x0 = std::min(x0, t.x[k]), x1 = std::max(x1, t.x[k]), y0 = std::min(y0, t.y[k]), y1 = std::max(y1, t.y[k]);
  const int64_t G = std::clamp<int64_t>(static_cast<int64_t>(std::sqrt(static_cast<double>(F))), 1, 1024);
  const double cw = std::max(x1 - x0, 1e-30) / G, ch = std::max(y1 - y0, 1e-30) / G;
  auto cell_x = [&](double x) { return std::clamp<int64_t>(static_cast<int64_t>((x - x0) / cw), 0, G - 1); };
  auto cell_y = [&](double y) { return std::clamp<int64_t>(static_cast<int64_t>((y - y0) / ch), 0, G - 1); };
  std::vector<std::array<double, 4>> box(static_cast<size_t>(F));
  std::vector<std::vector<int32_t>> cells(static_cast<size_t>(G * G));
  for (int64_t f = 0; f < F; ++f) {
    const Tri2& t = tri[static_cast<size_t>(f)];
    auto& b = box[static_cast<size_t>(f)];
    b = {std::min({t.x[0], t.x[1], t.x[2]}), std::min({t.y[0], t.y[1], t.y[2]}), std::max({t.x[0], t.x[1], t.x[2]}),
         std::max({t.y[0], t.y[1], t.y[2]})};
    if (uv_area[static_cast<size_t>(f)] == 0) continue;
    for (int64_t cy = cell_y(b[1]); cy <= cell_y(b[3]); ++cy)
      for (int64_t cx = cell_x(b[0]); cx <= cell_x(b[2]); ++cx) cells[static_cast<size_t>(cy * G + cx)].push_back(static_cast<int32_t>(f));
  }
  const double eps = 1e-9 * std::max(x1 - x0, y1 - y0);
  for (int64_t cy = 0; cy < G; ++cy)
    for (int64_t cx = 0; cx < G; ++cx) {
      const auto& c = cells[static_cast<size_t>(cy * G + cx)];
      for (size_t i = 0; i < c.size(); ++i)
        for (size_t j = i + 1; j < c.size(); ++j) {
          const auto& a = box[static_cast<size_t>(c[i])];
          const auto& b = box[static_cast<size_t>(c[j])];
          if (a[2] < b[0] || b[2] < a[0] || a[3] < b[1] || b[3] < a[1]) continue;
          if (cell_x(std::max(a[0], b[0])) != cx || cell_y(std::max(a[1], b[1])) != cy) continue;  // counted elsewhere
          if (!triangles_overlap(tri[static_cast<size_t>(c[i])], tri[static_cast<size_t>(c[j])], eps)) continue;
          ++r.overlapping_face_pairs;
          if (r.overlap_examples.size() < 8) r.overlap_examples.emplace_back(std::min(c[i], c[j]), std::max(c[i], c[j]));
        }
    }
  if (raster_resolution > 0) {
    r.raster_resolution = raster_resolution;
    const UvRaster raster = rasterize_uv(mesh, raster_resolution, raster_resolution);
    r.raster_overlapping_texels = raster.overlapping_texels;
    r.coverage = static_cast<double>(raster.covered_texels()) / static_cast<double>(raster_resolution * raster_resolution);
  }
  return r;
}

std::vector<int64_t> label_components(const io::TriMesh& mesh, const std::vector<int32_t>& vertex_label,
                                      int32_t num_labels) {
  HF_CHECK(static_cast<int64_t>(vertex_label.size()) == mesh.num_vertices(), "label_components: ", vertex_label.size(),
           " labels for ", mesh.num_vertices(), " vertices");
  std::vector<int32_t> parent(vertex_label.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int32_t a = f[k], b = f[(k + 1) % 3];
      if (vertex_label[static_cast<size_t>(a)] == vertex_label[static_cast<size_t>(b)])
        parent[static_cast<size_t>(find_root(parent, a))] = find_root(parent, b);
    }
  std::vector<int64_t> comps(static_cast<size_t>(num_labels), 0);
  for (size_t v = 0; v < vertex_label.size(); ++v) {
    const int32_t l = vertex_label[v];
    if (l >= 0 && l < num_labels && find_root(parent, static_cast<int32_t>(v)) == static_cast<int32_t>(v)) ++comps[static_cast<size_t>(l)];
  }
  return comps;
}

TemplateReport check_template(const HeadTemplate& t, const TemplateCheckOptions& options) {
  TemplateReport r;
  r.name = t.name;
  r.expected_boundary_loops = options.expected_boundary_loops;
  r.paired_parts = options.paired_parts;
  r.topology = check_topology(t.mesh);
  r.uv = check_uvs(t.mesh, options.raster_resolution);
  const auto& names = part_names();
  const int32_t P = static_cast<int32_t>(names.size());
  std::vector<int64_t> comps(static_cast<size_t>(P), 0), counts(static_cast<size_t>(P), 0);
  if (static_cast<int64_t>(t.vertex_part.size()) == t.mesh.num_vertices()) {
    comps = label_components(t.mesh, t.vertex_part, P);
    for (int32_t p : t.vertex_part)
      if (p >= 0 && p < P) ++counts[static_cast<size_t>(p)];
  }
  for (int32_t p = 0; p < P; ++p) r.parts.push_back({names[static_cast<size_t>(p)], counts[static_cast<size_t>(p)], comps[static_cast<size_t>(p)]});
  if (options.require_landmarks)
    for (const auto& want : landmark_names()) {
      bool found = false;
      for (const auto& [n, v] : t.landmarks) found = found || (n == want && v >= 0 && v < t.mesh.num_vertices());
      if (!found) r.missing_landmarks.push_back(want);
    }
  return r;
}

std::vector<std::string> TemplateReport::problems() const {
  std::vector<std::string> p;
  auto say = [&](auto... parts) {
    std::ostringstream s;
    (s << ... << parts);
    p.push_back(s.str());
  };
  const auto& tp = topology;
  if (tp.non_manifold_edges) say(tp.non_manifold_edges, " edges are shared by more than two faces");
  if (tp.non_manifold_vertices) say(tp.non_manifold_vertices, " vertices have faces that do not form one fan");
  if (tp.misoriented_edges) say(tp.misoriented_edges, " edges join faces of opposite orientation");
  if (tp.degenerate_faces) say(tp.degenerate_faces, " faces repeat a vertex");
  if (tp.unused_vertices) say(tp.unused_vertices, " vertices are used by no face");
  if (expected_boundary_loops >= 0 && static_cast<int64_t>(tp.boundary_loops.size()) != expected_boundary_loops) {
    std::ostringstream sizes;
    for (size_t i = 0; i < tp.boundary_loops.size(); ++i) sizes << (i ? ", " : "") << tp.boundary_loops[i];
    say(tp.boundary_loops.size(), " boundary loops (edge counts: ", tp.boundary_loops.empty() ? "none" : sizes.str(),
        "), expected ", expected_boundary_loops);
  }
  if (!uv.has_uvs) {
    say("the mesh has no UVs");
  } else {
    if (uv.uvs_outside_unit_square)
      say(uv.uvs_outside_unit_square, " UVs lie outside [0, 1] (range u ", uv.u_min, "..", uv.u_max, ", v ", uv.v_min,
          "..", uv.v_max, ")");
    if (uv.zero_area_faces) say(uv.zero_area_faces, " faces have zero area in UV");
    if (uv.overlapping_face_pairs) {
      std::ostringstream ex;
      for (size_t i = 0; i < uv.overlap_examples.size(); ++i)
        ex << (i ? ", " : "") << uv.overlap_examples[i].first << "/" << uv.overlap_examples[i].second;
      say(uv.overlapping_face_pairs, " pairs of faces overlap in UV (e.g. faces ", ex.str(), ")");
    }
    if (uv.raster_overlapping_texels)
      say(uv.raster_overlapping_texels, " texels of the ", uv.raster_resolution, "^2 UV raster are covered twice");
  }
  for (const auto& part : parts) {
    const bool paired = std::find(paired_parts.begin(), paired_parts.end(), part.name) != paired_parts.end();
    if (part.vertices == 0) say("part '", part.name, "' has no vertices");
    else if (part.components > (paired ? 2 : 1))
      say("part '", part.name, "' falls into ", part.components, " pieces (expected ", paired ? "1 or 2" : "1", ")");
  }
  if (!missing_landmarks.empty()) {
    std::ostringstream m;
    for (size_t i = 0; i < missing_landmarks.size(); ++i) m << (i ? ", " : "") << missing_landmarks[i];
    say("missing landmarks: ", m.str());
  }
  return p;
}

std::string TemplateReport::summary() const {
  std::ostringstream s;
  s << "template '" << name << "': " << topology.vertices << " vertices, " << topology.faces << " faces, "
    << topology.edges << " edges, Euler characteristic " << topology.euler_characteristic << ", "
    << topology.boundary_loops.size() << " boundary loops";
  if (!topology.boundary_loops.empty()) {
    s << " (";
    for (size_t i = 0; i < topology.boundary_loops.size(); ++i) s << (i ? ", " : "") << topology.boundary_loops[i];
    s << " edges)";
  }
  s << "\n";
  if (uv.has_uvs)
    s << "UV: u " << uv.u_min << ".." << uv.u_max << ", v " << uv.v_min << ".." << uv.v_max << ", overlapping pairs "
      << uv.overlapping_face_pairs << ", raster " << uv.raster_resolution << "^2 overlaps " << uv.raster_overlapping_texels
      << ", coverage " << uv.coverage << ", area ratio " << uv.area_ratio_min << ".." << uv.area_ratio_max
      << ", anisotropy p95 " << uv.anisotropy_p95 << " max " << uv.anisotropy_max << "\n";
  s << "parts:";
  for (const auto& p : parts) s << " " << p.name << "=" << p.vertices << "v/" << p.components << "c";
  s << "\n";
  return s.str();
}

}  // namespace hf::data
