// Per-UV tangent frames (see tangents.h): the textbook construction (Lengyel, "Computing tangent space basis vectors
// for an arbitrary mesh", 2001) with MikkTSpace's angle weights.
#include "render/tangents.h"

#include <algorithm>
#include <cmath>

#include "framework/core/error.h"

namespace hf::render {

Vec3 orthogonal_to(const Vec3& t, const Vec3& n) {
  Vec3 o = sub(t, scale(n, dot(n, t)));
  if (dot(o, o) > 1e-12f) return normalized(o);
  // Degenerate: any axis not parallel to n.
  const Vec3 axis = std::fabs(n[0]) < 0.9f ? Vec3{1.f, 0.f, 0.f} : Vec3{0.f, 1.f, 0.f};
  o = sub(axis, scale(n, dot(n, axis)));
  return dot(o, o) > 0.f ? normalized(o) : Vec3{1.f, 0.f, 0.f};
}

std::vector<Tangent> uv_tangents(const io::TriMesh& mesh, const std::vector<Vec3>& vertex_normals) {
  HF_CHECK(mesh.has_uvs(), "tangents: the mesh has no UVs");
  HF_CHECK(vertex_normals.size() == mesh.positions.size(), "tangents: ", vertex_normals.size(),
           " vertex normals for ", mesh.positions.size(), " vertices");
  const size_t T = mesh.uvs.size();
  std::vector<Vec3> tan(T, Vec3{0.f, 0.f, 0.f}), bit(T, Vec3{0.f, 0.f, 0.f});
  std::vector<int32_t> owner(T, -1);  // the first vertex using each UV index
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const auto& tu = mesh.face_uvs[f];
    const Vec3 p[3] = {mesh.positions[static_cast<size_t>(t[0])], mesh.positions[static_cast<size_t>(t[1])],
                       mesh.positions[static_cast<size_t>(t[2])]};
    const auto& w0 = mesh.uvs[static_cast<size_t>(tu[0])];
    const auto& w1 = mesh.uvs[static_cast<size_t>(tu[1])];
    const auto& w2 = mesh.uvs[static_cast<size_t>(tu[2])];
    for (int k = 0; k < 3; ++k)
      if (owner[static_cast<size_t>(tu[k])] < 0) owner[static_cast<size_t>(tu[k])] = t[k];
    const Vec3 e1 = sub(p[1], p[0]), e2 = sub(p[2], p[0]);
    const float du1 = w1[0] - w0[0], dv1 = w1[1] - w0[1], du2 = w2[0] - w0[0], dv2 = w2[1] - w0[1];
    const float det = du1 * dv2 - du2 * dv1;
    if (!(std::fabs(det) > 1e-20f)) continue;  // no UV area: this face says nothing about the frame
    const float r = 1.f / det;
    const Vec3 ft = normalized(scale(sub(scale(e1, dv2), scale(e2, dv1)), r));
    const Vec3 fb = normalized(scale(sub(scale(e2, du1), scale(e1, du2)), r));
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = normalized(sub(p[(k + 1) % 3], p[k])), b = normalized(sub(p[(k + 2) % 3], p[k]));
      const float angle = std::acos(std::clamp(dot(a, b), -1.f, 1.f));
      const size_t at = static_cast<size_t>(tu[k]);
      tan[at] = add(tan[at], scale(ft, angle));
      bit[at] = add(bit[at], scale(fb, angle));
    }
  }
  std::vector<Tangent> out(T);
  for (size_t i = 0; i < T; ++i) {
    const Vec3 n = owner[i] >= 0 ? vertex_normals[static_cast<size_t>(owner[i])] : Vec3{0.f, 0.f, 1.f};
    const Vec3 nn = dot(n, n) > 0.f ? n : Vec3{0.f, 0.f, 1.f};
    const Vec3 t = orthogonal_to(tan[i], nn);
    const float w = dot(cross(nn, t), bit[i]) < 0.f ? -1.f : 1.f;
    out[i] = {t[0], t[1], t[2], w};
  }
  return out;
}

}  // namespace hf::render
