// QSlim decimation through OpenMesh's Decimater (Garland & Heckbert 1997; Ranjan et al. 2018, spec §2.1) with a
// quadric module that is OpenMesh's ModQuadricT plus boundary constraint planes.
#include "models/mesh_vae/hierarchy/qslim_decimate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Utils/vector_cast.hh>  // QuadricT.hh uses vector_traits without including it
#include <OpenMesh/Core/Geometry/QuadricT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModBaseT.hh>

#include "framework/core/error.h"

namespace hf::mesh_vae {
namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
using DMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

// ModQuadricT (area-weighted face planes, cost Q0 + Q1 at the kept vertex) plus, for every boundary edge, the plane
// through it perpendicular to its face, weighted kBoundaryPenalty * length^2: COMA leaves open boundaries (neck,
// eyes, mouth, a part's rim) unprotected, so they would erode at zero cost wherever the surface is flat.
template <class MeshT>
class ModBoundaryQuadricT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModBoundaryQuadricT, MeshT, BoundaryQuadric);

  explicit ModBoundaryQuadricT(MeshT& mesh) : Base(mesh, false) { Base::mesh().add_property(quadrics_); }
  ~ModBoundaryQuadricT() override { Base::mesh().remove_property(quadrics_); }

  void initialize() override {
    using Q = OpenMesh::Geometry::Quadricd;
    MeshT& m = Base::mesh();
    for (auto v : m.vertices()) m.property(quadrics_, v).clear();
    for (auto f : m.faces()) {
      auto fv = m.fv_iter(f);
      const auto h0 = *fv, h1 = *++fv, h2 = *++fv;
      const OpenMesh::Vec3d p0 = m.point(h0), p1 = m.point(h1), p2 = m.point(h2);
      OpenMesh::Vec3d n = (p1 - p0) % (p2 - p0);
      const double len = n.norm();
      if (!(len > 0)) continue;  // a zero-area face has no plane
      n /= len;
      Q q(n[0], n[1], n[2], -(p0 | n));
      q *= 0.5 * len;
      m.property(quadrics_, h0) += q;
      m.property(quadrics_, h1) += q;
      m.property(quadrics_, h2) += q;
    }
    for (auto h : m.halfedges()) {
      if (!m.is_boundary(h)) continue;
      if (on_midline(m.from_vertex_handle(h)) && on_midline(m.to_vertex_handle(h))) continue;  // a cut, no boundary
      const auto face = m.face_handle(m.opposite_halfedge_handle(h));
      const auto a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
      const OpenMesh::Vec3d pa = m.point(a), e = m.point(b) - pa;
      OpenMesh::Vec3d n = m.calc_face_normal(face);
      OpenMesh::Vec3d c = e % n;
      const double len = c.norm();
      if (!(len > 0)) continue;
      c /= len;
      Q q(c[0], c[1], c[2], -(pa | c));
      q *= kBoundaryPenalty * e.sqrnorm();
      m.property(quadrics_, a) += q;
      m.property(quadrics_, b) += q;
    }
  }

  // Mirrored decimation of a half mesh: which vertices lie on the midline (empty: none), and whether only they may go.
  void set_midline(std::vector<char> midline) { midline_ = std::move(midline); }
  void set_midline_only(bool only) { midline_only_ = only; }

  float collapse_priority(const CollapseInfo& ci) override {
    if (!midline_.empty()) {
      const bool m0 = midline_[static_cast<size_t>(ci.v0.idx())], m1 = midline_[static_cast<size_t>(ci.v1.idx())];
      if ((m0 && !m1) || (midline_only_ && !m0)) return Base::ILLEGAL_COLLAPSE;  // the midline stays on x = 0
    }
    // A midline vertex's quadric holds the planes of one half; its mirror half adds as much on the midline.
    OpenMesh::Geometry::Quadricd q = Base::mesh().property(quadrics_, ci.v0);
    if (on_midline(ci.v0)) q *= 2.0;
    OpenMesh::Geometry::Quadricd q1 = Base::mesh().property(quadrics_, ci.v1);
    if (on_midline(ci.v1)) q1 *= 2.0;
    q += q1;
    return static_cast<float>(std::max(0.0, q(ci.p1)));  // rounding must not make a legal collapse look illegal (< 0)
  }

  void postprocess_collapse(const CollapseInfo& ci) override {
    Base::mesh().property(quadrics_, ci.v1) += Base::mesh().property(quadrics_, ci.v0);
  }

 private:
  bool on_midline(typename MeshT::VertexHandle v) const {
    return !midline_.empty() && midline_[static_cast<size_t>(v.idx())];
  }

  OpenMesh::VPropHandleT<OpenMesh::Geometry::Quadricd> quadrics_;
  std::vector<char> midline_;
  bool midline_only_ = false;
};

// Refuses what OpenMesh's add_face would refuse (or silently patch), with a message naming the face.
void check_faces(int64_t num_vertices, const std::vector<std::array<int32_t, 3>>& faces, const std::string& what) {
  std::map<std::pair<int32_t, int32_t>, int> directed;
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto& t = faces[f];
    for (int k = 0; k < 3; ++k)
      HF_CHECK(t[k] >= 0 && t[k] < num_vertices, what, ": face ", f, " has vertex index ", t[k], " (the mesh has ",
               num_vertices, " vertices)");
    HF_CHECK(t[0] != t[1] && t[1] != t[2] && t[0] != t[2], what, ": face ", f, " (", t[0], ", ", t[1], ", ", t[2],
             ") repeats a vertex");
    for (int k = 0; k < 3; ++k) {
      const auto key = std::make_pair(t[k], t[(k + 1) % 3]);
      HF_CHECK(++directed[key] == 1, what, ": face ", f, " uses the edge ", key.first, " -> ", key.second,
               " a second time (a non-manifold edge or inconsistent orientation)");
    }
  }
}

// The OpenMesh mesh of positions and faces, with the status the decimater needs; errors name the face OpenMesh refuses.
void build_mesh(DMesh& mesh, const std::vector<std::array<double, 3>>& positions,
                const std::vector<std::array<int32_t, 3>>& faces, const std::string& what) {
  std::vector<DMesh::VertexHandle> vh;
  vh.reserve(positions.size());
  for (const auto& p : positions) vh.push_back(mesh.add_vertex(DMesh::Point(p[0], p[1], p[2])));
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto& t = faces[f];
    const auto fh = mesh.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
    HF_CHECK(fh.is_valid(), what, ": OpenMesh cannot add face ", f, " (", t[0], ", ", t[1], ", ", t[2],
             "): a non-manifold vertex");
  }
  // our own references: the decimater releases the status it requested when it is destroyed
  mesh.request_vertex_status();
  mesh.request_edge_status();
  mesh.request_face_status();
}

// A face rotated to start at its smallest index (same orientation).
std::array<int32_t, 3> canonical(std::array<int32_t, 3> t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

// A vertex's side: the midline (its own mirror), the half that is decimated (x below its mirror's) or the other.
enum Side : char { kMid, kHalf, kOther };
Side mirror_side(const std::vector<std::array<double, 3>>& positions, const std::vector<int32_t>& mirror, int64_t v) {
  return mirror[v] == v ? kMid : positions[v][0] < positions[mirror[v]][0] ? kHalf : kOther;
}

}  // namespace

std::string mirror_problem(const std::vector<std::array<double, 3>>& positions,
                           const std::vector<std::array<int32_t, 3>>& faces, const std::vector<int32_t>& mirror) {
  const int64_t nv = static_cast<int64_t>(positions.size());
  if (static_cast<int64_t>(mirror.size()) != nv)
    return detail::concat("the mirror map has ", mirror.size(), " entries for ", nv, " vertices");
  for (int64_t v = 0; v < nv; ++v)
    if (mirror[v] < 0 || mirror[v] >= nv || mirror[mirror[v]] != v)
      return detail::concat("the mirror map sends vertex ", v, " to ", mirror[v], ", which is not mapped back to it");
  std::set<std::array<int32_t, 3>> face_set;
  for (const auto& t : faces) face_set.insert(canonical(t));
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto& t = faces[f];
    if (!face_set.count(canonical({mirror[t[0]], mirror[t[2]], mirror[t[1]]})))
      return detail::concat("face ", f, " (", t[0], ", ", t[1], ", ", t[2], ") has no mirror image among the faces");
    int n[3] = {0, 0, 0};
    for (int32_t v : t) ++n[static_cast<int>(mirror_side(positions, mirror, v))];
    if (n[kMid] == 3 || (n[kHalf] > 0 && n[kOther] > 0))
      return detail::concat("face ", f, " (", t[0], ", ", t[1], ", ", t[2], ") ",
                            n[kMid] == 3 ? "lies on the midline" : "crosses the midline", ", so the mesh has no two halves");
  }
  return "";
}

Decimation qslim_decimate(const std::vector<std::array<double, 3>>& positions,
                          const std::vector<std::array<int32_t, 3>>& faces, int64_t target_vertices,
                          const std::string& what) {
  const int64_t nv = static_cast<int64_t>(positions.size());
  HF_CHECK(target_vertices >= 1 && target_vertices <= nv, what, ": cannot decimate ", nv, " vertices to ",
           target_vertices);
  check_faces(nv, faces, what);

  DMesh mesh;
  build_mesh(mesh, positions, faces, what);

  Decimation out;
  if (target_vertices < nv) {
    OpenMesh::Decimater::DecimaterT<DMesh> decimater(mesh);
    ModBoundaryQuadricT<DMesh>::Handle quadric;
    decimater.add(quadric);
    HF_CHECK(decimater.initialize(), what, ": OpenMesh's decimater did not initialise");
    decimater.decimate_to(static_cast<size_t>(target_vertices));
  }
  std::vector<int32_t> coarse_index(positions.size(), -1);
  for (auto v : mesh.vertices()) {
    if (mesh.status(v).deleted()) continue;
    coarse_index[v.idx()] = static_cast<int32_t>(out.kept.size());
    out.kept.push_back(v.idx());
  }
  HF_CHECK(static_cast<int64_t>(out.kept.size()) == target_vertices, what, ": decimation stopped at ",
           out.kept.size(), " of ", nv, " vertices, above the target of ", target_vertices,
           " (no further edge collapse keeps the mesh manifold); use a smaller factor");
  for (auto f : mesh.faces()) {
    if (mesh.status(f).deleted()) continue;
    std::array<int32_t, 3> t{};
    int k = 0;
    for (auto v : mesh.fv_range(f)) t[k++] = coarse_index[v.idx()];
    out.faces.push_back(canonical(t));
  }
  return out;
}

Decimation qslim_decimate_mirrored(const std::vector<std::array<double, 3>>& positions,
                                   const std::vector<std::array<int32_t, 3>>& faces,
                                   const std::vector<int32_t>& mirror, int64_t target_vertices,
                                   const std::string& what) {
  const int64_t nv = static_cast<int64_t>(positions.size());
  HF_CHECK(target_vertices >= 1 && target_vertices <= nv, what, ": cannot decimate ", nv, " vertices to ",
           target_vertices);
  check_faces(nv, faces, what);
  const std::string problem = mirror_problem(positions, faces, mirror);
  HF_CHECK(problem.empty(), what, ": ", problem);
  // Sides: the midline (its own mirror), the half that is decimated (x below its mirror's) and the other.
  std::vector<char> side(static_cast<size_t>(nv));
  for (int64_t v = 0; v < nv; ++v) side[v] = mirror_side(positions, mirror, v);
  std::vector<int32_t> half_index(static_cast<size_t>(nv), -1), full_index;
  for (int64_t v = 0; v < nv; ++v)
    if (side[v] != kOther) half_index[v] = static_cast<int32_t>(full_index.size()), full_index.push_back(static_cast<int32_t>(v));
  std::vector<std::array<double, 3>> half_positions;
  for (int32_t v : full_index) half_positions.push_back(positions[v]);
  std::vector<std::array<int32_t, 3>> half_faces;
  int64_t midline = 0;
  for (int64_t v = 0; v < nv; ++v) midline += side[v] == kMid;
  for (const auto& t : faces)
    if (side[t[0]] != kOther && side[t[1]] != kOther && side[t[2]] != kOther)
      half_faces.push_back({half_index[t[0]], half_index[t[1]], half_index[t[2]]});

  DMesh mesh;
  auto alive = [&](bool midline_only) {  // (decimate_to would count the deleted vertices too)
    int64_t n = 0;
    for (auto v : mesh.vertices())
      n += !mesh.status(v).deleted() && (!midline_only || side[full_index[v.idx()]] == kMid);
    return n;
  };
  auto total = [&] { return 2 * alive(false) - alive(true); };  // a half vertex stands for two, a midline one for one
  std::vector<char> on_midline(full_index.size());
  for (size_t i = 0; i < full_index.size(); ++i) on_midline[i] = side[full_index[i]] == kMid;
  // One queue for the midline and the half, in steps that cannot overshoot (n collapses remove n to 2n in all); a
  // midline collapse for an odd remainder. (Decimating the midline first to the rest's share, 50.6 % of it kept
  // against 50 % on the built-in head instead of QSlim's 60 %, made F's centre line rougher: docs/results.md.)
  build_mesh(mesh, half_positions, half_faces, what + " (one half)");
  if (target_vertices < nv) {
    OpenMesh::Decimater::DecimaterT<DMesh> decimater(mesh);
    ModBoundaryQuadricT<DMesh>::Handle quadric;
    decimater.add(quadric);
    decimater.module(quadric).set_midline(on_midline);
    HF_CHECK(decimater.initialize(), what, ": OpenMesh's decimater did not initialise");
    for (int64_t n = total(); n > target_vertices + 1; n = total())
      if (decimater.decimate(static_cast<size_t>((n - target_vertices) / 2)) == 0) break;
    decimater.module(quadric).set_midline_only(true);
    if (total() == target_vertices + 1) decimater.decimate(1);
  }
  std::vector<int32_t> coarse_index(static_cast<size_t>(nv), -1);
  for (auto v : mesh.vertices())
    if (!mesh.status(v).deleted()) {
      const int32_t w = full_index[v.idx()];
      coarse_index[w] = 0;
      coarse_index[mirror[w]] = 0;
    }
  Decimation out;
  for (int64_t v = 0; v < nv; ++v)
    if (coarse_index[v] == 0) coarse_index[v] = static_cast<int32_t>(out.kept.size()), out.kept.push_back(v);
  const int64_t kept = static_cast<int64_t>(out.kept.size());
  HF_CHECK(kept == target_vertices || kept == target_vertices + 1, what, ": mirrored decimation stopped at ", kept,
           " of ", nv, " vertices, above the target of ", target_vertices,
           " (no further symmetric edge collapse keeps the mesh manifold); use a smaller factor");
  for (auto f : mesh.faces()) {
    if (mesh.status(f).deleted()) continue;
    std::array<int32_t, 3> t{};
    int k = 0;
    for (auto v : mesh.fv_range(f)) t[k++] = full_index[v.idx()];
    out.faces.push_back(canonical({coarse_index[t[0]], coarse_index[t[1]], coarse_index[t[2]]}));
    out.faces.push_back(canonical({coarse_index[mirror[t[0]]], coarse_index[mirror[t[2]]], coarse_index[mirror[t[1]]]}));
  }
  check_faces(kept, out.faces, what + " (decimated and mirrored)");
  return out;
}

}  // namespace hf::mesh_vae
