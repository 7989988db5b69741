// The COMA mesh hierarchy (Ranjan et al. 2018; spec §2.1) of a template and of each of its part sub-meshes
// (Aliari et al. 2023; spec §2.2): quadric edge-collapse decimation onto existing vertices (OpenMesh Decimater),
// 0/1 down-sampling matrices, barycentric up-sampling matrices and the Chebyshev-scaled Laplacian of every level.
// Cached in HDF5, keyed by the template's hash and the factors.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "framework/ops/sparse.h"
#include "framework/io/mesh/mesh.h"

namespace hf::data { struct HeadTemplate; }

namespace hf::mesh_vae {

// One mesh and its coarser versions. Level 0 is the input mesh; level l + 1 keeps ceil(V_l / factors[l]) vertices.
struct MeshHierarchy {
  std::vector<int64_t> num_vertices;            // [L + 1]
  std::vector<std::vector<std::array<int32_t, 3>>> faces;  // [L + 1] faces of each level (indices of that level)
  std::vector<SparseMatrixPtr> laplacians;      // [L + 1] L~ = -D^-1/2 A D^-1/2 (lambda_max = 2), V_l x V_l
  std::vector<SparseMatrixPtr> down;            // [L] V_{l+1} x V_l selection (one 1 per row)
  std::vector<SparseMatrixPtr> up;              // [L] V_l x V_{l+1} barycentric weights, rows sum to 1
  std::vector<std::vector<int64_t>> kept;       // [L] for each level l + 1 vertex, its index in level l
  int64_t levels() const { return static_cast<int64_t>(down.size()); }
};

// A part's sub-mesh: the template's faces whose three vertices all lie in the part, re-indexed.
struct PartMesh {
  std::string name;
  std::vector<int64_t> vertices;  // template vertex index of each sub-mesh vertex (increasing)
  MeshHierarchy hierarchy;
};

struct TemplateHierarchy {
  std::string template_hash;
  std::vector<int64_t> full_factors, part_factors;
  MeshHierarchy full;
  std::vector<PartMesh> parts;  // part_names() order
  bool mirrored = false;        // built with mirror-symmetric decimation (see MirrorHierarchy)
  bool from_cache = false;      // read from cache_file rather than built
  std::string cache_warning;    // why an unusable cache file was rebuilt ("" when it was fine or absent)
};

// Builds the hierarchy of a mesh (positions drive the quadrics; they never move). Errors name `what`. With a
// `mirror` map (mirror[v]: v's mirror image in x, see mirror_vertices), every level is decimated mirror-symmetrically
// (qslim_decimate_mirrored, which may keep one vertex more than ceil(V_l / factor)) and its up-sampling averaged with
// its mirror image, so that down- and up-sampling commute with the mirror.
MeshHierarchy build_hierarchy(const io::TriMesh& mesh, const std::vector<int64_t>& factors,
                              const std::string& what = "mesh", const std::vector<int32_t>& mirror = {});

// The mirror image (x -> -x) of every vertex: the vertex within `tolerance` of (-x, y, z), itself on the midline;
// std::nullopt when some vertex has none or the pairing is not one to one.
std::optional<std::vector<int32_t>> mirror_vertices(const std::vector<std::array<float, 3>>& positions,
                                                    double tolerance);

// Whether a template's hierarchy is decimated mirror-symmetrically (issue 18): off (plain QSlim, how checkpoints
// written before the option were built), on (the template must be mirror-symmetric, parts included) or auto (on when
// it is).
enum class MirrorHierarchy { off, on, automatic };
MirrorHierarchy parse_mirror_hierarchy(const std::string& value);

// The V_coarse x V_fine 0/1 matrix picking fine vertex kept[i] for coarse vertex i.
SparseMatrixPtr selection_matrix(int64_t fine_vertices, const std::vector<int64_t>& kept);

// The part sub-mesh of `part` (an index into part_names()): the template's faces whose three vertices all carry the
// part's label, re-indexed onto `vertices` (the vertices of those faces, increasing). Vertices labelled with the part
// that lie in no such face are left out. Errors name the part when it has no such face.
io::TriMesh part_submesh(const data::HeadTemplate& tmpl, int32_t part, std::vector<int64_t>& vertices);

// The scaled Laplacian of a triangle mesh's edge graph on `num_vertices` vertices.
SparseMatrixPtr chebyshev_laplacian(int64_t num_vertices, const std::vector<std::array<int32_t, 3>>& faces);

// The whole template's hierarchy and each part's. With a non-empty `cache_file`, reads it when it holds the same
// template hash and factors, and otherwise builds and (atomically) writes it; a cache file that cannot be read or
// fails its checks is rebuilt with a warning on stderr (also in cache_warning), never trusted.
TemplateHierarchy build_template_hierarchy(const data::HeadTemplate& tmpl, const std::vector<int64_t>& full_factors,
                                           const std::vector<int64_t>& part_factors,
                                           const std::filesystem::path& cache_file = {},
                                           MirrorHierarchy mirror = MirrorHierarchy::off);

}  // namespace hf::mesh_vae
