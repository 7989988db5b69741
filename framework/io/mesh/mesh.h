// Triangle meshes with UVs: OBJ and PLY reading through OpenMesh, OBJ and PLY writing of our own, a topology check.
//
// TriMesh is the plain form the networks use:
//   positions [V][3]  vertex positions, in file order (vertex i = the i-th `v` line of an OBJ);
//   faces     [F][3]  vertex indices (0-based) of each triangle, winding as in the file;
//   uvs       [T][2]  texture coordinates (u, v), v up (the OBJ convention: image row = (1 - v) * H);
//   face_uvs  [F][3]  indices into uvs for the corners of each triangle (empty when the file has no UVs).
// UV seams: a vertex may have several UVs (OBJ `f v/vt` with vt != v), so UVs are indexed per face corner.
// OpenMesh keeps them per halfedge (values, not indices); with seams the reader numbers the distinct (u, v) pairs in
// order of first use by the faces, so two `vt` lines with the same value become one UV. A mesh without seams (PLY
// vertex u/v or s/t; an OBJ where every vertex is used and has one UV, like a glTF export) gets uvs[i] = UV of
// vertex i and face_uvs == faces. PLY per-face `texcoord` lists (MeshLab's seam form) are not read by OpenMesh:
// such a file comes back without UVs.
// Polygons are triangulated as fans from their first corner: (a, b, c, d) -> (a, b, c), (a, c, d);
// source_face[t] is the index of the file's face that triangle t came from.
// Reading refuses (hf::Error naming the file) an unreadable file, a face OpenMesh cannot add (non-manifold edge or
// vertex, repeated vertex, bad index: OpenMesh would silently duplicate vertices or drop the face), and a file
// without faces. OpenMesh's own log lines are captured and quoted in our message instead of going to stderr.
// Writing keeps one `v` line per vertex in TriMesh order (OpenMesh's writer is not used, so nothing is merged or
// reordered), writes `vt` lines in uvs order and `f v/vt` triangles (1-based), to a temporary file in the target
// folder renamed over the target when complete. Values are printed in the shortest form that reads back exactly.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/core/tensor.h"

namespace hf::io {

struct TriMesh {
  std::vector<std::array<float, 3>> positions;
  std::vector<std::array<int32_t, 3>> faces;
  std::vector<std::array<float, 2>> uvs;
  std::vector<std::array<int32_t, 3>> face_uvs;
  std::vector<int32_t> source_face;  // per triangle: index of the file's polygon (empty for meshes built by hand)

  int64_t num_vertices() const { return static_cast<int64_t>(positions.size()); }
  int64_t num_faces() const { return static_cast<int64_t>(faces.size()); }
  bool has_uvs() const { return !face_uvs.empty(); }
};

// Reads an .obj or .ply file (by extension, case-insensitive).
TriMesh read_mesh(const std::filesystem::path& path);

// Checks the mesh's own consistency (index ranges, sizes of face_uvs); errors name `what`.
void validate_mesh(const TriMesh& mesh, const std::string& what = "mesh");

// Writes an OBJ: `v` lines in vertex order, `vt` lines in uvs order, `f v/vt v/vt v/vt` (or `f v v v`) triangles.
// `mtllib` (if not empty) is written as a `mtllib` line with `usemtl material`.
void write_obj(const std::filesystem::path& path, const TriMesh& mesh, const std::string& mtllib = "");

// Writes a binary little-endian PLY: vertex x y z (float) and, when the mesh has one UV per vertex
// (face_uvs == faces, uvs.size() == V), vertex u v; faces as uchar-counted int lists. A mesh with UV seams has no
// per-vertex PLY form: that is an error (write an OBJ instead).
void write_ply(const std::filesystem::path& path, const TriMesh& mesh);

// "" when mesh and tmpl have the same vertex count, face count and face vertex indices; otherwise a sentence naming
// the first mismatch (the counts, or the first face whose indices differ, with both index triples).
std::string topology_mismatch(const TriMesh& mesh, const TriMesh& tmpl);
// Throws hf::Error "<what> does not match the template's topology: <mismatch>".
void check_same_topology(const TriMesh& mesh, const TriMesh& tmpl, const std::string& what = "mesh");

// Tensors for the networks: positions float32 [V, 3], faces int64 [F, 3], uvs float32 [T, 2], face_uvs int64 [F, 3].
Tensor positions_tensor(const TriMesh& mesh);
Tensor faces_tensor(const TriMesh& mesh);
Tensor uvs_tensor(const TriMesh& mesh);
Tensor face_uvs_tensor(const TriMesh& mesh);

}  // namespace hf::io
