// The built-in head template's measurable properties (issue 5 "Built-in template"): topology, UV atlas, parts,
// landmarks, masks, symmetry, identity basis, determinism; plus its preview figures (written when HF_FIGURE_DIR is
// set: HF_FIGURE_DIR=docs/figures ./build/headforge-tests --gtest_filter='BuiltinHead.Figures').
#include "datasets/template/builtin_head.h"

#include <gtest/gtest.h>

#include <set>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>

#include "datasets/template/template_checks.h"
#include "datasets/template/uv_raster.h"
#include "framework/io/image/image.h"
#include "render/rasterizer.h"
#include "tests/support/op_check.h"

namespace hf::data {
namespace {

const HeadTemplate& head() {
  static const HeadTemplate t = builtin_head_template();
  return t;
}

std::array<float, 3> P(int32_t v) { return head().mesh.positions[static_cast<size_t>(v)]; }

TEST(BuiltinHead, SizeAndScale) {
  const HeadTemplate& t = head();
  EXPECT_EQ(t.name, "builtin");
  EXPECT_GE(t.num_vertices(), 2500);
  EXPECT_LE(t.num_vertices(), 5000);
  validate_template(t);
  // Human scale in cm: skull width (without the ears) ~15, chin to crown ~23, the face looking along +z.
  float skull_x = 0, top = -1e9f, max_z = -1e9f;
  for (size_t v = 0; v < t.mesh.positions.size(); ++v) {
    const auto& p = t.mesh.positions[v];
    if (t.vertex_part[v] != part_index("ears")) skull_x = std::max(skull_x, std::abs(p[0]));
    top = std::max(top, p[1]);
    max_z = std::max(max_z, p[2]);
  }
  EXPECT_NEAR(2 * skull_x, 15.0, 1.5);
  EXPECT_NEAR(top - P(t.landmark("chin"))[1], 23.0, 1.5);
  EXPECT_EQ(P(t.landmark("nose_tip"))[2], max_z);
}

TEST(BuiltinHead, ManifoldWithTheNeckAsOnlyBoundary) {
  const HeadTemplate& t = head();
  TemplateCheckOptions o;
  o.expected_boundary_loops = 1;
  const TemplateReport r = check_template(t, o);
  EXPECT_TRUE(r.problems().empty()) << r.summary() << r.problems().front();
  EXPECT_EQ(r.topology.non_manifold_edges, 0);
  EXPECT_EQ(r.topology.non_manifold_vertices, 0);
  EXPECT_EQ(r.topology.misoriented_edges, 0);
  EXPECT_EQ(r.topology.euler_characteristic, 1);  // a sphere with one hole
  const auto loops = boundary_loop_vertices(t.mesh);
  ASSERT_EQ(loops.size(), 1u);
  for (int32_t v : loops[0]) EXPECT_NEAR(P(v)[1], -19.0, 1e-3);  // the neck cut
  // Outward orientation: the signed volume is positive (closing the neck with a fan does not change the sign).
  double vol = 0;
  for (const auto& f : t.mesh.faces) {
    const auto a = P(f[0]), b = P(f[1]), c = P(f[2]);
    vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  EXPECT_GT(vol, 1000.0);
}

TEST(BuiltinHead, OneCleanUvAtlas) {
  const HeadTemplate& t = head();
  const UvReport r = check_uvs(t.mesh, 512);
  EXPECT_EQ(r.uvs_outside_unit_square, 0);
  EXPECT_EQ(r.zero_area_faces, 0);
  EXPECT_EQ(r.overlapping_face_pairs, 0);
  EXPECT_EQ(r.raster_overlapping_texels, 0);
  EXPECT_GT(r.coverage, 0.5);
  // Every triangle keeps its orientation in UV (no chart is mirrored).
  for (size_t f = 0; f < t.mesh.faces.size(); ++f) {
    const auto& fu = t.mesh.face_uvs[f];
    const auto a = t.mesh.uvs[static_cast<size_t>(fu[0])], b = t.mesh.uvs[static_cast<size_t>(fu[1])],
               c = t.mesh.uvs[static_cast<size_t>(fu[2])];
    ASSERT_GT((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]), 0.f) << "face " << f;
  }
  // The face gets a large share: the face parts (not ears, not rest of head) cover over a third of the texels.
  const UvRaster raster = rasterize_uv(t.mesh, 256, 256);
  int64_t face_texels = 0;
  for (int32_t f : raster.face)
    if (f >= 0) {
      const int part = t.vertex_part[static_cast<size_t>(t.mesh.faces[static_cast<size_t>(f)][0])];
      face_texels += part != part_index("ears") && part != part_index("rest_of_head");
    }
  EXPECT_GT(static_cast<double>(face_texels) / raster.covered_texels(), 0.33);
  // Stretch stays bounded (the face chart has 4x the others' texel density per area by design; measured 11.4 and
  // 2.6 with the default options, see docs/datasets.md).
  EXPECT_LT(r.area_ratio_max / r.area_ratio_min, 15.0);
  EXPECT_LT(r.anisotropy_p95, 3.0);
}

TEST(BuiltinHead, PartsAreConnected) {
  const HeadTemplate& t = head();
  const auto comps = label_components(t.mesh, t.vertex_part, static_cast<int32_t>(part_names().size()));
  for (size_t p = 0; p < part_names().size(); ++p) {
    const int64_t n = std::count(t.vertex_part.begin(), t.vertex_part.end(), static_cast<int32_t>(p));
    EXPECT_GT(n, 10) << part_names()[p];
    EXPECT_EQ(comps[p], part_names()[p] == "ears" ? 2 : 1) << part_names()[p];
  }
  // Parts sit where they should: the nose in front of the eyes, the lips below the nose, the chin below the lips,
  // the forehead above the eyes, the ears at the sides.
  std::map<int, std::array<double, 4>> mean;  // x, |x|, y, z
  std::map<int, int> count;
  for (size_t v = 0; v < t.mesh.positions.size(); ++v) {
    const auto& p = t.mesh.positions[v];
    auto& m = mean[t.vertex_part[v]];
    m[0] += p[0], m[1] += std::abs(p[0]), m[2] += p[1], m[3] += p[2];
    ++count[t.vertex_part[v]];
  }
  for (auto& [k, m] : mean)
    for (double& x : m) x /= count[k];
  const int nose = part_index("nose"), eyes = part_index("eyes"), lips = part_index("lips"), chin = part_index("chin"),
            forehead = part_index("forehead"), ears = part_index("ears"), cheeks = part_index("cheeks");
  EXPECT_GT(mean[nose][3], mean[eyes][3]);
  EXPECT_LT(mean[lips][2], mean[nose][2]);
  EXPECT_LT(mean[chin][2], mean[lips][2]);
  EXPECT_GT(mean[forehead][2], mean[eyes][2]);
  EXPECT_GT(mean[ears][1], 6.5);
  EXPECT_GT(mean[cheeks][1], mean[nose][1]);
  for (const int p : {nose, lips, chin, forehead, eyes, cheeks, ears}) EXPECT_NEAR(mean[p][0], 0.0, 1e-4);  // symmetric
}

TEST(BuiltinHead, LandmarksAtSensiblePlaces) {
  const HeadTemplate& t = head();
  for (const auto& n : landmark_names()) EXPECT_NO_THROW(t.landmark(n)) << n;
  const auto tip = P(t.landmark("nose_tip"));
  EXPECT_NEAR(tip[0], 0.f, 1e-5);
  const auto mirror = builtin_head_mirror();
  auto expect_pair = [&](const char* right, const char* left) {
    const int32_t r = t.landmark(right), l = t.landmark(left);
    EXPECT_EQ(mirror[static_cast<size_t>(r)], l) << right;
    EXPECT_LT(P(r)[0], -0.5f) << right;  // the subject's right is -x
    EXPECT_NEAR(P(r)[0], -P(l)[0], 1e-5);
    EXPECT_NEAR(P(r)[1], P(l)[1], 1e-5);
  };
  expect_pair("eye_outer_right", "eye_outer_left");
  expect_pair("eye_inner_right", "eye_inner_left");
  expect_pair("mouth_right", "mouth_left");
  expect_pair("ear_top_right", "ear_top_left");
  const auto eo = P(t.landmark("eye_outer_right")), ei = P(t.landmark("eye_inner_right"));
  const auto mouth = P(t.landmark("mouth_right")), chin = P(t.landmark("chin")), ear = P(t.landmark("ear_top_right"));
  EXPECT_LT(eo[0], ei[0] - 2.0f);  // eye width ~3 cm
  EXPECT_GT(ei[2], eo[2]);         // the outer corner lies further back
  EXPECT_GT(eo[1], tip[1] + 2.f);  // eyes above the nose tip
  EXPECT_LT(mouth[1], tip[1] - 1.f);
  EXPECT_LT(chin[1], mouth[1] - 3.f);
  EXPECT_NEAR(chin[0], 0.f, 1e-5);
  EXPECT_LT(ear[0], -6.f);
  EXPECT_GT(ear[1], eo[1] - 1.5f);  // the ear top near the eye level
  EXPECT_EQ(t.vertex_part[static_cast<size_t>(t.landmark("ear_top_right"))], part_index("ears"));
}

TEST(BuiltinHead, MirrorSymmetric) {
  const HeadTemplate& t = head();
  const auto mirror = builtin_head_mirror();
  ASSERT_EQ(static_cast<int64_t>(mirror.size()), t.num_vertices());
  for (size_t v = 0; v < mirror.size(); ++v) {
    const auto a = P(static_cast<int32_t>(v)), b = P(mirror[v]);
    ASSERT_EQ(mirror[static_cast<size_t>(mirror[v])], static_cast<int32_t>(v));
    ASSERT_NEAR(a[0], -b[0], 1e-5) << v;
    ASSERT_NEAR(a[1], b[1], 1e-5) << v;
    ASSERT_NEAR(a[2], b[2], 1e-5) << v;
    ASSERT_EQ(t.vertex_part[v], t.vertex_part[static_cast<size_t>(mirror[v])]) << v;
  }
}

std::vector<std::set<int32_t>> neighbours(const HeadTemplate& t) {
  std::vector<std::set<int32_t>> nb(static_cast<size_t>(t.num_vertices()));
  for (const auto& f : t.mesh.faces)
    for (int k = 0; k < 3; ++k) {
      nb[static_cast<size_t>(f[k])].insert(f[(k + 1) % 3]);
      nb[static_cast<size_t>(f[k])].insert(f[(k + 2) % 3]);
    }
  return nb;
}

// F's Chebyshev filters see the mesh graph: the centre columns (front centre line and back seam) must not differ
// from the rest. An earlier layout gave them 4 and 8 neighbours in turn, and F's heads a line down the middle.
// One vertex is left with 4, at the back of the crown cap: the back seam's quads send 3 edges up where the front's
// send 1, and a mirror-symmetric cap closing on one crown vertex needs the front's count on both seams.
TEST(BuiltinHead, CentreColumnsHaveSixNeighbours) {
  const HeadTemplate& t = head();
  const auto nb = neighbours(t);
  int centre = 0, four = 0;
  // Every centre-line vertex but those of the neck ring (the boundary).
  for (size_t v = 0; v < nb.size(); ++v) {
    const auto p = P(static_cast<int32_t>(v));
    if (std::abs(p[0]) > 1e-5f || p[1] < -18.99f) continue;
    ++centre;
    if (nb[v].size() == 4 && p[2] < 0 && p[1] > 5) {
      ++four;
      continue;
    }
    EXPECT_EQ(nb[v].size(), 6u) << "centre-line vertex " << v << " at y = " << p[1] << ", z = " << p[2];
  }
  EXPECT_LE(four, 1);
  EXPECT_GE(centre, 2 * (BuiltinHeadOptions{}.rows - 2));
}

// The crown (issue 18): once one vertex of 96 neighbours, a spike in F's heads; now rings of fewer vertices close the
// cap, no vertex has more than 8 neighbours, and the surface there is smooth in the mesh as in the shape.
TEST(BuiltinHead, CrownCapHasNoPole) {
  const HeadTemplate& t = head();
  const auto nb = neighbours(t);
  int32_t crown = 0;
  size_t max_valence = 0;
  for (size_t v = 0; v < nb.size(); ++v) {
    max_valence = std::max(max_valence, nb[v].size());
    if (P(static_cast<int32_t>(v))[1] > P(crown)[1]) crown = static_cast<int32_t>(v);
  }
  EXPECT_LE(max_valence, 8u);
  EXPECT_EQ(nb[static_cast<size_t>(crown)].size(), 6u);
  // Angle-weighted vertex normals (as the renderer shades) within 4 cm of the crown: each within 3 degrees of its
  // neighbours' mean, the crown's pointing up.
  std::vector<std::array<double, 3>> n(nb.size(), {0, 0, 0});
  for (const auto& f : t.mesh.faces) {
    std::array<std::array<double, 3>, 3> p{};
    for (int c = 0; c < 3; ++c)
      for (int x = 0; x < 3; ++x) p[static_cast<size_t>(c)][static_cast<size_t>(x)] = P(f[c])[x];
    auto sub = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
      return std::array<double, 3>{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    };
    auto unit = [](std::array<double, 3> a) {
      const double l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      for (double& x : a) x /= l;
      return a;
    };
    const auto e1 = sub(p[1], p[0]), e2 = sub(p[2], p[0]);
    const auto fn = unit({e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]});
    for (int c = 0; c < 3; ++c) {
      const auto a = unit(sub(p[static_cast<size_t>((c + 1) % 3)], p[static_cast<size_t>(c)]));
      const auto b = unit(sub(p[static_cast<size_t>((c + 2) % 3)], p[static_cast<size_t>(c)]));
      const double angle = std::acos(std::clamp(a[0] * b[0] + a[1] * b[1] + a[2] * b[2], -1.0, 1.0));
      for (int x = 0; x < 3; ++x) n[static_cast<size_t>(f[c])][static_cast<size_t>(x)] += angle * fn[static_cast<size_t>(x)];
    }
  }
  for (auto& v : n) {
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (double& x : v) x /= l;
  }
  EXPECT_GT(n[static_cast<size_t>(crown)][1], std::cos(3 * std::numbers::pi / 180));
  int near_crown = 0;
  double worst = 0;
  for (size_t v = 0; v < nb.size(); ++v) {
    double d2 = 0;
    for (int x = 0; x < 3; ++x) d2 += (P(static_cast<int32_t>(v))[x] - P(crown)[x]) * (P(static_cast<int32_t>(v))[x] - P(crown)[x]);
    if (d2 > 16) continue;
    std::array<double, 3> m{0, 0, 0};
    for (int32_t w : nb[v])
      for (int x = 0; x < 3; ++x) m[static_cast<size_t>(x)] += n[static_cast<size_t>(w)][static_cast<size_t>(x)];
    const double ml = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    const double c = (m[0] * n[v][0] + m[1] * n[v][1] + m[2] * n[v][2]) / ml;
    worst = std::max(worst, std::acos(std::min(1.0, c)) * 180 / std::numbers::pi);
    ++near_crown;
  }
  EXPECT_GE(near_crown, 20);
  EXPECT_LT(worst, 3.0) << "degrees between a crown-area vertex normal and its neighbours' mean";
}

TEST(BuiltinHead, Masks) {
  const HeadTemplate& t = head();
  ASSERT_EQ(t.masks.shape(), (Shape{5, 512, 512}));
  const std::vector<uint8_t> m = t.masks.to_vector<uint8_t>();
  const size_t plane = 512 * 512;
  const UvRaster raster = rasterize_uv(t.mesh, 512, 512);
  std::array<int64_t, 5> count{};
  for (size_t i = 0; i < plane; ++i) {
    for (size_t k = 0; k < 5; ++k) {
      ASSERT_LE(m[k * plane + i], 1);
      count[k] += m[k * plane + i];
      if (m[k * plane + i]) {
        ASSERT_GE(raster.face[i], 0) << mask_names()[k] << " outside the atlas";
      }
    }
    // Skin excludes lips, eyes and brows.
    if (m[i]) {
      ASSERT_EQ(m[plane + i] + m[2 * plane + i] + m[3 * plane + i], 0);
    }
  }
  for (size_t k = 0; k < 5; ++k) EXPECT_GT(count[k], 200) << mask_names()[k];
  EXPECT_GT(count[0], 10 * count[1]);  // far more skin than lips
  // Lips texels are lips-part triangles; the beard covers the chin.
  int64_t lips_in_part = 0, chin_texels = 0, chin_beard = 0;
  for (size_t i = 0; i < plane; ++i) {
    if (raster.face[i] < 0) continue;
    const auto& f = t.mesh.faces[static_cast<size_t>(raster.face[i])];
    const int part = t.vertex_part[static_cast<size_t>(f[0])];
    if (m[plane + i]) lips_in_part += part == part_index("lips");
    if (part == part_index("chin")) {
      ++chin_texels;
      chin_beard += m[4 * plane + i];
    }
  }
  EXPECT_GT(lips_in_part, count[1] * 6 / 10);
  EXPECT_GT(chin_beard, chin_texels * 7 / 10);
  // Other resolutions follow from masks_at.
  EXPECT_EQ(masks_at(t, 64).shape(), (Shape{5, 64, 64}));
}

TEST(BuiltinHead, IdentityBasis) {
  const HeadTemplate& t = head();
  const auto names = builtin_identity_mode_names();
  const int64_t K = static_cast<int64_t>(names.size()), V = t.num_vertices();
  EXPECT_GE(K, 20);
  EXPECT_LE(K, 40);
  ASSERT_EQ(t.identity_basis.shape(), (Shape{K, V, 3}));
  const std::vector<float> b = t.identity_basis.to_vector<float>();
  const auto mirror = builtin_head_mirror();
  for (int64_t k = 0; k < K; ++k) {
    const float* d = b.data() + k * V * 3;
    double mx = 0;
    for (int64_t i = 0; i < V * 3; ++i) mx = std::max(mx, static_cast<double>(std::abs(d[i])));
    EXPECT_GT(mx, 0.1) << names[static_cast<size_t>(k)];  // a visible change at 1 sd
    EXPECT_LT(mx, 2.0) << names[static_cast<size_t>(k)];  // and a plausible one
    // Plausible at +-1 sd: (almost) no triangle turns over.
    for (const float sign : {-1.f, 1.f}) {
      int64_t flipped = 0;
      for (const auto& f : t.mesh.faces) {
        std::array<std::array<double, 3>, 3> q{}, o{};
        for (int c = 0; c < 3; ++c)
          for (int x = 0; x < 3; ++x) {
            o[c][x] = P(f[c])[x];
            q[c][x] = o[c][x] + sign * d[f[c] * 3 + x];
          }
        auto normal = [](const std::array<std::array<double, 3>, 3>& p) {
          const double a[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
          const double b[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
          return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
        };
        const auto n0 = normal(o), n1 = normal(q);
        flipped += n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2] <= 0;
      }
      // (A couple of slivers where the rays graze the underside of the nose may turn: at most 1 in 1000 faces.)
      EXPECT_LE(flipped, t.mesh.num_faces() / 1000) << names[static_cast<size_t>(k)] << " at " << sign << " sd";
    }
    // Symmetric modes: the mirror vertex moves by the mirrored displacement.
    for (int64_t v = 0; v < V; ++v) {
      const int64_t w = mirror[static_cast<size_t>(v)];
      ASSERT_NEAR(d[v * 3], -d[w * 3], 1e-4) << names[static_cast<size_t>(k)];
      ASSERT_NEAR(d[v * 3 + 1], d[w * 3 + 1], 1e-4) << names[static_cast<size_t>(k)];
    }
  }
  // Local modes stay local: most of the displacement of a part's mode lies in (or next to) that part.
  auto share_in = [&](const std::string& mode, const std::vector<std::string>& parts) {
    const int64_t k = std::find(names.begin(), names.end(), mode) - names.begin();
    double in = 0, all = 0;
    for (int64_t v = 0; v < V; ++v) {
      double e = 0;
      for (int c = 0; c < 3; ++c) e += b[static_cast<size_t>((k * V + v) * 3 + c)] * b[static_cast<size_t>((k * V + v) * 3 + c)];
      all += e;
      for (const auto& p : parts) in += t.vertex_part[static_cast<size_t>(v)] == part_index(p) ? e : 0;
    }
    return in / all;
  };
  EXPECT_GT(share_in("nose_length", {"nose"}), 0.5);
  EXPECT_GT(share_in("ear_size", {"ears"}), 0.5);
  EXPECT_GT(share_in("lip_fullness", {"lips"}), 0.5);
  EXPECT_GT(share_in("chin_length", {"chin"}), 0.3);
  EXPECT_GT(share_in("nose_rbf0", {"nose"}), 0.3);
}

TEST(BuiltinHead, DeterministicAndOptions) {
  BuiltinHeadOptions o;
  o.columns = 48;
  o.rows = 24;
  o.mask_resolution = 64;
  o.random_modes_per_part = 1;
  test::expect_same_for_1_and_4_threads([&] {
    const HeadTemplate t = builtin_head_template(o);
    return std::make_tuple(t.mesh.positions, t.mesh.uvs, t.vertex_part, t.masks.to_vector<uint8_t>(),
                           t.identity_basis.to_vector<float>(), template_hash(t));
  });
  const HeadTemplate small = builtin_head_template(o);
  EXPECT_EQ(small.num_vertices(), 1037);  // 48 a ring below the crown cap, fewer in it, and the crown
  EXPECT_EQ(small.masks.shape(), (Shape{5, 64, 64}));
  EXPECT_EQ(small.identity_basis.size(0), static_cast<int64_t>(builtin_identity_mode_names(o).size()));
  TemplateCheckOptions c;
  c.expected_boundary_loops = 1;
  c.raster_resolution = 128;
  c.paired_parts = {"ears", "cheeks"};  // this coarse grid has no ring through the strip joining the cheeks
  EXPECT_TRUE(check_template(small, c).problems().empty()) << check_template(small, c).summary();
  o.columns = 50;
  test::expect_error([&] { builtin_head_template(o); }, {"columns", "multiple of 4"});
}

// Renders the head (front, 3/4, profile) and the parts in UV; checks the silhouettes and, with HF_FIGURE_DIR, writes
// builtin_head.png and builtin_uv_parts.png there.
TEST(BuiltinHead, Figures) {
  const HeadTemplate& t = head();
  const char* dir = std::getenv("HF_FIGURE_DIR");
  const int64_t size = dir ? 320 : 64;
  render::RenderSettings s;
  s.width = s.height = size;
  s.supersample = dir ? 3 : 1;
  std::vector<Tensor> views;
  for (const float yaw : {0.f, -40.f, -90.f}) {
    const render::Camera cam = render::orbit_camera({0.f, -1.5f, 0.f}, 95.f, yaw, 5.f, 20.f);
    render::Light light;
    light.direction = {-0.4f, 0.5f, 1.f};
    views.push_back(render::render_mesh(t.mesh, cam, light, nullptr, s));
    // The head fills a good part of the view and does not touch its left and right borders.
    const render::Fragments f = render::rasterize(t.mesh, cam, size, size);
    EXPECT_GT(f.covered_pixels(), size * size / 5);
    for (int64_t r = 0; r < size; ++r) {
      EXPECT_LT(f.face[static_cast<size_t>(r * size)], 0);
      EXPECT_LT(f.face[static_cast<size_t>(r * size + size - 1)], 0);
    }
  }
  // Parts coloured in UV (and the mask outlines), as a 512^2 image.
  const std::array<std::array<float, 3>, 8> colours = {{{0.90f, 0.55f, 0.45f}, {0.55f, 0.75f, 0.95f},
                                                        {0.95f, 0.85f, 0.35f}, {0.45f, 0.80f, 0.50f},
                                                        {0.75f, 0.60f, 0.90f}, {0.90f, 0.30f, 0.40f},
                                                        {0.35f, 0.65f, 0.70f}, {0.80f, 0.80f, 0.78f}}};
  const int64_t R = dir ? 512 : 64;
  const UvRaster raster = rasterize_uv(t.mesh, R, R);
  Tensor uv_img = Tensor::ones({3, R, R});
  float* o = uv_img.data<float>();
  for (int64_t i = 0; i < R * R; ++i) {
    const int32_t f = raster.face[static_cast<size_t>(i)];
    if (f < 0) continue;
    const auto& tri = t.mesh.faces[static_cast<size_t>(f)];
    const auto& b = raster.bary[static_cast<size_t>(i)];
    const int corner = static_cast<int>(std::max_element(b.begin(), b.end()) - b.begin());
    const auto& c = colours[static_cast<size_t>(t.vertex_part[static_cast<size_t>(tri[corner])])];
    for (int ch = 0; ch < 3; ++ch) o[ch * R * R + i] = c[static_cast<size_t>(ch)];
  }
  if (!dir) return;
  const std::filesystem::path out(dir);
  io::ImageWriteOptions w;
  w.tensor = io::ColorEncoding::srgb;
  w.file = io::ColorEncoding::srgb;
  io::write_image(out / "builtin_head.png", render::hstack_images(views), w);
  io::write_image(out / "builtin_uv_parts.png", uv_img, w);
  // A parts view in 3D as well, for checking the labels by eye.
  render::RenderSettings ps = s;
  std::vector<float> vc;
  for (int32_t p : t.vertex_part)
    for (int ch = 0; ch < 3; ++ch) vc.push_back(colours[static_cast<size_t>(p)][static_cast<size_t>(ch)]);
  ps.vertex_colors = Tensor::from_vector(vc, {t.num_vertices(), 3});
  std::vector<Tensor> part_views;
  for (const float yaw : {0.f, -40.f, -90.f})
    part_views.push_back(render::render_mesh(t.mesh, render::orbit_camera({0.f, -1.5f, 0.f}, 95.f, yaw, 5.f, 20.f),
                                             render::Light{}, nullptr, ps));
  io::write_image(out / "builtin_head_parts.png", render::hstack_images(part_views), w);
}

}  // namespace
}  // namespace hf::data
