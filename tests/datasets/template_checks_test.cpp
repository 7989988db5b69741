// Template measurements (datasets/template/template_checks.h) on small meshes with known defects.
#include "datasets/template/template_checks.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/support/op_check.h"

namespace hf::data {
namespace {

// An n x n grid of quads in the plane z = 0 with UVs (i / n, j / n), two counter-clockwise triangles per quad.
io::TriMesh grid_mesh(int n) {
  io::TriMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      m.positions.push_back({static_cast<float>(i), static_cast<float>(j), 0.f});
      m.uvs.push_back({static_cast<float>(i) / n, static_cast<float>(j) / n});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.faces.push_back({a, b, c});
      m.faces.push_back({a, c, d});
    }
  m.face_uvs = m.faces;
  return m;
}

bool mentions(const std::vector<std::string>& problems, const std::string& part) {
  return std::any_of(problems.begin(), problems.end(), [&](const std::string& p) { return p.find(part) != std::string::npos; });
}

HeadTemplate grid_template(int n) {
  HeadTemplate t;
  t.name = "grid";
  t.mesh = grid_mesh(n);
  t.vertex_part.assign(static_cast<size_t>(t.mesh.num_vertices()), 7);
  // One small block of each other part, in a row along the bottom edge.
  for (int p = 0; p < 7; ++p)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) t.vertex_part[static_cast<size_t>(j * (n + 1) + 3 * p + i)] = p;
  for (size_t k = 0; k < landmark_names().size(); ++k) t.landmarks.emplace_back(landmark_names()[k], static_cast<int32_t>(k));
  return t;
}

TEST(TemplateChecks, CleanGrid) {
  const HeadTemplate t = grid_template(24);
  TemplateCheckOptions o;
  o.expected_boundary_loops = 1;
  o.raster_resolution = 64;
  const TemplateReport r = check_template(t, o);
  EXPECT_TRUE(r.problems().empty()) << r.summary() << r.problems().front();
  EXPECT_EQ(r.topology.vertices, 25 * 25);
  EXPECT_EQ(r.topology.faces, 2 * 24 * 24);
  EXPECT_EQ(r.topology.euler_characteristic, 1);  // a disc
  ASSERT_EQ(r.topology.boundary_loops.size(), 1u);
  EXPECT_EQ(r.topology.boundary_loops[0], 4 * 24);
  EXPECT_EQ(r.uv.overlapping_face_pairs, 0);
  EXPECT_EQ(r.uv.raster_overlapping_texels, 0);
  EXPECT_NEAR(r.uv.coverage, 1.0, 1e-12);
  EXPECT_NEAR(r.uv.area_ratio_min, 1.0, 1e-5);
  EXPECT_NEAR(r.uv.area_ratio_max, 1.0, 1e-5);
  EXPECT_NEAR(r.uv.anisotropy_max, 1.0, 1e-5);
  for (const auto& p : r.parts) EXPECT_EQ(p.components, 1) << p.name;
}

TEST(TemplateChecks, HoleIsASecondBoundaryLoop) {
  HeadTemplate t = grid_template(10);
  // Remove the two triangles of an interior quad: a hole of 4 edges.
  const size_t quad = 2 * (5 * 10 + 5);
  t.mesh.faces.erase(t.mesh.faces.begin() + static_cast<long>(quad), t.mesh.faces.begin() + static_cast<long>(quad) + 2);
  t.mesh.face_uvs.erase(t.mesh.face_uvs.begin() + static_cast<long>(quad), t.mesh.face_uvs.begin() + static_cast<long>(quad) + 2);
  TemplateCheckOptions o;
  o.expected_boundary_loops = 1;
  o.raster_resolution = 32;
  const TemplateReport r = check_template(t, o);
  ASSERT_EQ(r.topology.boundary_loops.size(), 2u);
  EXPECT_EQ(r.topology.boundary_loops[1], 4);
  EXPECT_EQ(r.topology.euler_characteristic, 0);
  EXPECT_TRUE(mentions(r.problems(), "2 boundary loops")) << r.summary();
  const auto loops = boundary_loop_vertices(t.mesh);
  ASSERT_EQ(loops.size(), 2u);
  std::vector<int32_t> hole = loops[1];
  std::sort(hole.begin(), hole.end());
  EXPECT_EQ(hole, (std::vector<int32_t>{5 * 11 + 5, 5 * 11 + 6, 6 * 11 + 5, 6 * 11 + 6}));
}

TEST(TemplateChecks, OverlappingUvTrianglesAreFound) {
  HeadTemplate t = grid_template(8);
  // Give face 100 its own UVs, shifted half a quad onto its neighbours.
  const int32_t base = static_cast<int32_t>(t.mesh.uvs.size());
  for (int k = 0; k < 3; ++k) {
    auto uv = t.mesh.uvs[static_cast<size_t>(t.mesh.face_uvs[100][k])];
    uv[0] += 0.5f / 8;
    t.mesh.uvs.push_back(uv);
    t.mesh.face_uvs[100][k] = base + k;
  }
  TemplateCheckOptions o;
  o.raster_resolution = 64;
  const TemplateReport r = check_template(t, o);
  EXPECT_GE(r.uv.overlapping_face_pairs, 2);
  ASSERT_FALSE(r.uv.overlap_examples.empty());
  EXPECT_TRUE(r.uv.overlap_examples[0].first == 100 || r.uv.overlap_examples[0].second == 100);
  EXPECT_GT(r.uv.raster_overlapping_texels, 0);
  EXPECT_TRUE(mentions(r.problems(), "overlap in UV")) << r.summary();
  EXPECT_TRUE(mentions(r.problems(), "covered twice"));
}

TEST(TemplateChecks, TouchingUvTrianglesDoNotOverlap) {
  // Two triangles sharing only a corner, and two sharing an edge, in separate UV places.
  io::TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 0, 0}, {2, 1, 0}};
  m.faces = {{0, 1, 2}, {1, 3, 2}, {1, 4, 3}};
  m.uvs = {{0.f, 0.f}, {0.5f, 0.f}, {0.f, 0.5f}, {0.5f, 0.5f}, {1.f, 0.f}};
  m.face_uvs = {{0, 1, 2}, {1, 3, 2}, {1, 4, 3}};
  const UvReport r = check_uvs(m, 32);
  EXPECT_EQ(r.overlapping_face_pairs, 0);
  EXPECT_EQ(r.raster_overlapping_texels, 0);
  // Folding face 2 back over face 1 makes them overlap.
  m.uvs[4] = {0.1f, 0.4f};
  EXPECT_EQ(check_uvs(m, 32).overlapping_face_pairs, 1);
}

TEST(TemplateChecks, DisconnectedPartIsReported) {
  HeadTemplate t = grid_template(20);
  // A second island of "nose" (part 6) far from its block.
  t.vertex_part[static_cast<size_t>(15 * 21 + 15)] = 6;
  // Two islands of "ears" are allowed (one per side), three are not.
  t.vertex_part[static_cast<size_t>(10 * 21 + 2)] = 2;
  TemplateCheckOptions o;
  o.raster_resolution = 0;
  TemplateReport r = check_template(t, o);
  EXPECT_EQ(r.parts[6].components, 2);
  EXPECT_EQ(r.parts[2].components, 2);
  auto p = r.problems();
  EXPECT_TRUE(mentions(p, "part 'nose' falls into 2 pieces")) << r.summary();
  EXPECT_FALSE(mentions(p, "'ears'"));
  t.vertex_part[static_cast<size_t>(18 * 21 + 2)] = 2;
  EXPECT_TRUE(mentions(check_template(t, o).problems(), "part 'ears' falls into 3 pieces"));
  // An empty part.
  for (auto& l : t.vertex_part)
    if (l == 4) l = 7;
  EXPECT_TRUE(mentions(check_template(t, o).problems(), "part 'forehead' has no vertices"));
}

TEST(TemplateChecks, NonManifoldAndMissingLandmarks) {
  HeadTemplate t = grid_template(4);
  // A third face on the interior edge 0-6 (a fin), and a face with flipped winding.
  const int32_t extra = static_cast<int32_t>(t.mesh.positions.size());
  t.mesh.positions.push_back({0.5f, -0.5f, 1.f});
  t.mesh.uvs.push_back({0.5f, 0.5f});
  t.vertex_part.push_back(7);
  t.mesh.faces.push_back({0, 6, extra});
  t.mesh.face_uvs.push_back({0, 6, extra});
  std::swap(t.mesh.faces[3][1], t.mesh.faces[3][2]);
  std::swap(t.mesh.face_uvs[3][1], t.mesh.face_uvs[3][2]);
  t.landmarks.resize(3);
  TemplateCheckOptions o;
  o.raster_resolution = 0;
  const TemplateReport r = check_template(t, o);
  EXPECT_EQ(r.topology.non_manifold_edges, 1);
  EXPECT_GE(r.topology.misoriented_edges, 1);
  const auto p = r.problems();
  EXPECT_TRUE(mentions(p, "shared by more than two faces"));
  EXPECT_TRUE(mentions(p, "opposite orientation"));
  EXPECT_TRUE(mentions(p, "missing landmarks: eye_outer_left, nose_tip"));
}

TEST(TemplateChecks, NonManifoldVertex) {
  // Two triangles touching at one vertex only (a bow tie).
  io::TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  m.faces = {{0, 1, 2}, {0, 3, 4}};
  const MeshTopologyReport r = check_topology(m);
  EXPECT_EQ(r.non_manifold_vertices, 1);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.boundary_loops.size(), 2u);
}

TEST(TemplateChecks, LargeMeshIsFast) {
  // ICT-FaceKit scale: ~11k vertices, ~22k triangles.
  HeadTemplate t = grid_template(105);
  TemplateCheckOptions o;
  o.expected_boundary_loops = 1;
  const TemplateReport r = check_template(t, o);
  EXPECT_EQ(r.topology.faces, 2 * 105 * 105);
  EXPECT_EQ(r.uv.overlapping_face_pairs, 0);
  EXPECT_TRUE(r.problems().empty()) << r.summary();
}

}  // namespace
}  // namespace hf::data
