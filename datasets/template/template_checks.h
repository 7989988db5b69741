// Measurements of any HeadTemplate (issue 5's measurable template properties): edge and vertex manifoldness,
// orientation, boundary loops, Euler characteristic, UV range, exact UV triangle overlaps (grid-accelerated) and the
// raster overlap check, UV stretch, per-part connectivity and landmark presence. Used by the built-in template's
// tests and the ICT-FaceKit and imported templates; fast enough for tens of thousands of triangles.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "datasets/template/head_template.h"

namespace hf::data {

struct MeshTopologyReport {
  int64_t vertices = 0, faces = 0, edges = 0;
  int64_t non_manifold_edges = 0;     // edges shared by more than two faces
  int64_t misoriented_edges = 0;      // interior edges both faces traverse in the same direction
  int64_t non_manifold_vertices = 0;  // vertices whose faces do not form one fan (a disc or a half-disc)
  int64_t unused_vertices = 0;        // vertices no face uses
  int64_t degenerate_faces = 0;       // faces with a repeated vertex index
  std::vector<int64_t> boundary_loops;  // edge count of each boundary loop, largest first
  int64_t euler_characteristic = 0;   // V - E + F (over used vertices)
};
MeshTopologyReport check_topology(const io::TriMesh& mesh);

// Vertex lists of the boundary loops, largest first (each loop in order along the boundary).
std::vector<std::vector<int32_t>> boundary_loop_vertices(const io::TriMesh& mesh);

struct UvReport {
  bool has_uvs = false;
  float u_min = 0, u_max = 0, v_min = 0, v_max = 0;
  int64_t uvs_outside_unit_square = 0;
  int64_t zero_area_faces = 0;                             // faces with no area in UV
  int64_t overlapping_face_pairs = 0;                      // pairs whose UV triangles share interior area
  std::vector<std::pair<int32_t, int32_t>> overlap_examples;  // the first few such pairs (face indices)
  int64_t raster_resolution = 0;
  int64_t raster_overlapping_texels = 0;  // rasterize_uv at raster_resolution^2
  double coverage = 0;                    // fraction of texel centres covered
  // Stretch: per face (UV area share) / (3D area share); 1 everywhere for an area-preserving atlas.
  double area_ratio_min = 0, area_ratio_max = 0;
  // Anisotropy: ratio of the singular values of the 3D -> UV map per face (1 = conformal).
  double anisotropy_max = 0, anisotropy_p95 = 0;
};
// Exact overlap count of UV triangles: separating-axis test on every pair whose UV bounding boxes meet in a grid
// cell; shared edges and corners do not count as overlap.
UvReport check_uvs(const io::TriMesh& mesh, int64_t raster_resolution = 512);

// Connected components of each label's vertex set over the mesh's edges between vertices of that label.
std::vector<int64_t> label_components(const io::TriMesh& mesh, const std::vector<int32_t>& vertex_label,
                                      int32_t num_labels);

struct PartReport {
  std::string name;
  int64_t vertices = 0, components = 0;
};

struct TemplateCheckOptions {
  int64_t raster_resolution = 512;
  int64_t expected_boundary_loops = -1;            // -1: any number
  std::vector<std::string> paired_parts = {"ears"};  // parts allowed one piece per side (2 components)
  bool require_landmarks = true;                    // every landmark_names() entry must be present
};

struct TemplateReport {
  std::string name;
  MeshTopologyReport topology;
  UvReport uv;
  std::vector<PartReport> parts;  // part_names() order
  std::vector<std::string> missing_landmarks;
  int64_t expected_boundary_loops = -1;
  std::vector<std::string> paired_parts;
  // Every failed property, one sentence each; empty for a clean template.
  std::vector<std::string> problems() const;
  std::string summary() const;  // a few lines for logs and docs
};

TemplateReport check_template(const HeadTemplate& t, const TemplateCheckOptions& options = {});

}  // namespace hf::data
