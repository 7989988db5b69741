// Tangent frames from the UVs, for tangent-space normal maps (the `render` verb's shading, the glTF export's
// TANGENT attribute). MikkTSpace-like: each face's tangent dp/du and bitangent dp/dv (from its positions and UVs)
// are accumulated, angle-weighted, at its corners, then made orthogonal to the vertex normal (Gram-Schmidt) with a
// handedness sign w, so bitangent = w * cross(normal, tangent) points along +v (OBJ convention, v up). A normal
// map's x follows the tangent (+u) and y the bitangent (+v upwards in the image), the OpenGL convention that
// `headforge maps normals` writes.
#pragma once
#include <array>
#include <vector>

#include "framework/io/mesh/mesh.h"
#include "render/vec3.h"

namespace hf::render {

using Tangent = std::array<float, 4>;  // unit xyz orthogonal to the normal, w = +1 or -1

// One tangent per UV index (mesh.uvs), made orthogonal to the normal of the first vertex that uses it.
// `vertex_normals` is vertex_normals(mesh). A UV index whose faces have no UV area (or none at all) gets a unit
// vector orthogonal to its normal and w = +1, so every tangent is well formed. Needs mesh UVs.
std::vector<Tangent> uv_tangents(const io::TriMesh& mesh, const std::vector<Vec3>& vertex_normals);

// `t` minus its component along the unit `n`, normalised; any
// unit vector orthogonal to `n` when that vanishes.
Vec3 orthogonal_to(const Vec3& t, const Vec3& n);

}  // namespace hf::render
