// QSlim edge-collapse decimation onto existing vertices (Garland & Heckbert 1997; COMA's qslim_decimator_transformer,
// Ranjan et al. 2018; spec §2.1), through OpenMesh's Decimater: every collapse removes one vertex and keeps the other
// where it is, so the coarse mesh is a subset of the input's vertices.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hf::mesh_vae {

struct Decimation {
  std::vector<int64_t> kept;                      // input vertex index of each coarse vertex (increasing)
  std::vector<std::array<int32_t, 3>> faces;      // coarse faces, indices into `kept`, orientation kept
};

// Boundary constraint planes (Garland & Heckbert 1997 §6.1) carry this weight relative to the face planes.
inline constexpr double kBoundaryPenalty = 100.0;

// Decimates to exactly `target_vertices` vertices. Errors (naming `what`): a face with a repeated or out-of-range
// vertex, a non-manifold edge, and a mesh on which no further legal collapse exists before the target is reached.
Decimation qslim_decimate(const std::vector<std::array<double, 3>>& positions,
                          const std::vector<std::array<int32_t, 3>>& faces, int64_t target_vertices,
                          const std::string& what);

// Why `mirror` (see qslim_decimate_mirrored) does not split the mesh into two mirrored halves; "" when it does.
std::string mirror_problem(const std::vector<std::array<double, 3>>& positions,
                           const std::vector<std::array<int32_t, 3>>& faces, const std::vector<int32_t>& mirror);

// Mirror-symmetric QSlim (issue 18): `mirror[v]` is v's mirror image in x (mirror[mirror[v]] == v, v itself on the
// midline). Decimates one half (x below the mirror's, cut open along the midline, a midline vertex's quadric counting
// both halves' planes; a midline vertex only collapses along the midline) and mirrors the result onto the other, so
// the kept vertices and the faces are mirror-closed. Keeps `target_vertices`, or one more for an odd remainder (a
// mesh without a midline keeps an even count).
// Errors (naming `what`), besides qslim_decimate's: any mirror_problem.
Decimation qslim_decimate_mirrored(const std::vector<std::array<double, 3>>& positions,
                                   const std::vector<std::array<int32_t, 3>>& faces,
                                   const std::vector<int32_t>& mirror, int64_t target_vertices,
                                   const std::string& what);

}  // namespace hf::mesh_vae
