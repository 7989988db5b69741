// The preview rasteriser (render/rasterizer.h): coverage of a known triangle, depth order, texture lookup,
// determinism across thread counts.
#include "render/rasterizer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/threads.h"
#include "framework/io/image/image.h"
#include "tests/support/op_check.h"

namespace hf::render {
namespace {

// A camera at z = d looking at the origin with a 90-degree field of view: the plane z = 0 maps x, y in [-d, d] onto
// the whole image.
Camera square_camera(float d) {
  Camera c;
  c.eye = {0.f, 0.f, d};
  c.target = {0.f, 0.f, 0.f};
  c.fov_y_degrees = 90.f;
  return c;
}

io::TriMesh one_triangle(float ext = 1.f) {
  io::TriMesh m;
  m.positions = {{-1.f, -1.f, 0.f}, {ext, -1.f, 0.f}, {-1.f, ext, 0.f}};
  m.faces = {{0, 1, 2}};
  m.uvs = {{0.f, 0.f}, {1.f, 0.f}, {0.f, 1.f}};
  m.face_uvs = {{0, 1, 2}};
  return m;
}

TEST(Rasterizer, TriangleCoversTheLowerLeftHalf) {
  // 8x8 pixels over [-1, 1]^2: the triangle x + y <= 0.1 (lower left, image rows grow downwards).
  const Fragments f = rasterize(one_triangle(1.1f), square_camera(1.f), 8, 8);
  int64_t covered = 0;
  for (int64_t r = 0; r < 8; ++r)
    for (int64_t c = 0; c < 8; ++c) {
      const double x = -1 + (c + 0.5) / 4, y = 1 - (r + 0.5) / 4;
      const bool inside = x + y < 0.1;  // no pixel centre lies on the hypotenuse
      EXPECT_EQ(f.face[static_cast<size_t>(r * 8 + c)] == 0, inside) << "pixel " << r << "," << c;
      covered += inside;
      if (inside) {
        const auto& b = f.bary[static_cast<size_t>(r * 8 + c)];
        EXPECT_NEAR(b[1], (x + 1) / 2.1, 1e-5);  // the corner at (1.1, -1)
        EXPECT_NEAR(b[2], (y + 1) / 2.1, 1e-5);  // the corner at (-1, 1.1)
        EXPECT_NEAR(f.depth[static_cast<size_t>(r * 8 + c)], 1.f, 1e-5);
      }
    }
  EXPECT_EQ(f.covered_pixels(), covered);
  EXPECT_EQ(covered, 36);
}

TEST(Rasterizer, SharedEdgeBelongsToOneTriangle) {
  // A square of two triangles whose diagonal passes through pixel centres: every pixel is covered exactly once.
  io::TriMesh m;
  m.positions = {{-1.f, -1.f, 0.f}, {1.f, -1.f, 0.f}, {1.f, 1.f, 0.f}, {-1.f, 1.f, 0.f}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  const Fragments f = rasterize(m, square_camera(1.f), 7, 7);
  EXPECT_EQ(f.covered_pixels(), 49);
  int64_t first = 0;
  for (int32_t face : f.face) first += face == 0;
  EXPECT_TRUE(first == 21 || first == 28) << first;  // the 7 centres on the diagonal go to one face, not both
}

TEST(Rasterizer, NearerTriangleWinsWhateverTheOrder) {
  for (const bool near_first : {true, false}) {
    io::TriMesh m;
    const float zs[2] = {near_first ? 0.5f : -0.5f, near_first ? -0.5f : 0.5f};
    for (int t = 0; t < 2; ++t) {
      const int32_t b = static_cast<int32_t>(m.positions.size());
      m.positions.push_back({-1.f, -1.f, zs[t]});
      m.positions.push_back({1.f, -1.f, zs[t]});
      m.positions.push_back({0.f, 1.f, zs[t]});
      m.faces.push_back({b, b + 1, b + 2});
    }
    const Fragments f = rasterize(m, square_camera(3.f), 16, 16);
    const int32_t nearer = near_first ? 0 : 1;
    const size_t centre = 8 * 16 + 8;
    EXPECT_EQ(f.face[centre], nearer);
    EXPECT_NEAR(f.depth[centre], 2.5f, 1e-4);
  }
}

TEST(Rasterizer, PerspectiveCorrectBarycentrics) {
  // A triangle receding in depth: the 3D point under each pixel, rebuilt from the barycentrics, projects back to it.
  io::TriMesh m;
  m.positions = {{-2.f, -1.f, -4.f}, {2.f, -1.f, 0.f}, {0.f, 1.5f, -2.f}};
  m.faces = {{0, 1, 2}};
  const Camera cam = square_camera(3.f);
  const Fragments f = rasterize(m, cam, 32, 32);
  ASSERT_GT(f.covered_pixels(), 50);
  for (int64_t r = 0; r < 32; ++r)
    for (int64_t c = 0; c < 32; ++c) {
      const size_t at = static_cast<size_t>(r * 32 + c);
      if (f.face[at] < 0) continue;
      double p[3] = {0, 0, 0};
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d) p[d] += f.bary[at][static_cast<size_t>(k)] * m.positions[static_cast<size_t>(k)][static_cast<size_t>(d)];
      const double z = 3.0 - p[2];
      EXPECT_NEAR((p[0] / z + 1) * 16, c + 0.5, 1e-3);
      EXPECT_NEAR((1 - p[1] / z) * 16, r + 0.5, 1e-3);
      EXPECT_NEAR(f.depth[at], z, 1e-4);
    }
}

TEST(Rasterizer, ShadingAndTexture) {
  RenderSettings s;
  s.width = s.height = 8;
  s.output_srgb = false;
  s.background = {0.f, 0.f, 1.f};
  Light light;
  light.direction = {0.f, 0.f, 1.f};  // head-on: shade = ambient + intensity
  light.ambient = 0.2f;
  light.intensity = 0.5f;
  // Texture: red on the left half, green on the right, linear values (no sRGB decode).
  Tensor tex = Tensor::zeros({3, 4, 4});
  float* t = tex.data<float>();
  for (int64_t r = 0; r < 4; ++r)
    for (int64_t c = 0; c < 4; ++c) t[(c < 2 ? 0 : 1) * 16 + r * 4 + c] = 1.f;
  s.texture_srgb = false;
  const Tensor img = render_mesh(one_triangle(), square_camera(1.f), light, &tex, s);
  const std::vector<float> px = img.to_vector<float>();
  auto at = [&](int ch, int r, int c) { return px[static_cast<size_t>(ch * 64 + r * 8 + c)]; };
  EXPECT_NEAR(at(0, 7, 0), 0.7f, 1e-5);  // u ~ 0.06: red * 0.7
  EXPECT_NEAR(at(1, 7, 0), 0.f, 1e-5);
  EXPECT_NEAR(at(1, 7, 5), 0.7f, 1e-5);  // u ~ 0.69: green
  EXPECT_NEAR(at(2, 0, 7), 1.f, 1e-6);   // background
  // Without texture: the base colour, shaded.
  const Tensor plain = render_mesh(one_triangle(), square_camera(1.f), light, nullptr, s);
  EXPECT_NEAR(plain.to_vector<float>()[7 * 8], s.base_color[0] * 0.7f, 1e-5);
}

TEST(Rasterizer, SupersamplingAveragesInLinearLight) {
  // One pixel over [-1, 1]^2, half covered by a white triangle on a black background: with 4x4 samples its linear
  // value is the share of the 16 sample centres the triangle covers (as the 4x4 visibility buffer counts them).
  RenderSettings s;
  s.width = s.height = 1;
  s.background = {0.f, 0.f, 0.f};
  s.base_color = {1.f, 1.f, 1.f};
  Light light;
  light.direction = {0.f, 0.f, 1.f};
  light.ambient = 0.f;
  light.intensity = 1.f;
  s.supersample = 4;
  s.output_srgb = false;
  const Fragments f = rasterize(one_triangle(), square_camera(1.f), 4, 4);
  const double share = static_cast<double>(f.covered_pixels()) / 16;
  EXPECT_NEAR(render_mesh(one_triangle(), square_camera(1.f), light, nullptr, s).to_vector<float>()[0], share, 1e-6);
  s.output_srgb = true;
  EXPECT_NEAR(render_mesh(one_triangle(), square_camera(1.f), light, nullptr, s).to_vector<float>()[0],
              io::linear_to_srgb(share), 1e-6);
  s.supersample = 0;
  test::expect_error([&] { render_mesh(one_triangle(), square_camera(1.f), light, nullptr, s); }, {"supersample"});
}

TEST(Rasterizer, SameImageForAnyThreadCount) {
  // A wavy grid seen obliquely: many overlapping triangles and depth ties.
  io::TriMesh m;
  const int n = 40;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.positions.push_back({-2.f + 4.f * i / n, -2.f + 4.f * j / n, 0.6f * std::sin(0.7f * i) * std::cos(0.5f * j)});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int32_t a = j * (n + 1) + i;
      m.faces.push_back({a, a + 1, a + n + 2});
      m.faces.push_back({a, a + n + 2, a + n + 1});
    }
  RenderSettings s;
  s.width = 96;
  s.height = 80;
  const Camera cam = orbit_camera({0.f, 0.f, 0.f}, 7.f, 30.f, 40.f);
  test::expect_same_for_1_and_4_threads([&] { return render_mesh(m, cam, Light{}, nullptr, s).to_vector<float>(); });
}

TEST(Rasterizer, RejectsBadInput) {
  Camera c = square_camera(1.f);
  c.target = c.eye;
  test::expect_error([&] { rasterize(one_triangle(), c, 4, 4); }, {"camera", "coincide"});
  test::expect_error([&] { rasterize(one_triangle(), square_camera(1.f), 0, 4); }, {"size must be positive"});
  Tensor bad = Tensor::zeros({4, 2, 2});
  io::TriMesh no_uv = one_triangle();
  no_uv.uvs.clear();
  no_uv.face_uvs.clear();
  test::expect_error([&] { render_mesh(one_triangle(), square_camera(1.f), Light{}, &bad); }, {"texture", "[3, H, W]"});
  Tensor tex = Tensor::zeros({3, 2, 2});
  test::expect_error([&] { render_mesh(no_uv, square_camera(1.f), Light{}, &tex); }, {"no UVs"});
}

// A sphere cap triangulated as the built-in head is (diagonals mirrored about the centre column, so its vertices'
// fans are lopsided): the angle-weighted normals match the sphere's; area weights tilt the centre column (issue 18).
TEST(Rasterizer, VertexNormalsIgnoreHowQuadsAreSplit) {
  const int n = 9;  // columns and rows of a 9 x 9 grid; column 4 is the centre
  const float radius = 10.f, step = 0.8f;
  io::TriMesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = (i - 4) * step, y = (j - 4) * step;
      m.positions.push_back({x, y, std::sqrt(radius * radius - x * x - y * y)});
    }
  auto at = [&](int i, int j) { return static_cast<int32_t>(j * n + i); };
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (i < 4) {
        m.faces.push_back({a, b, c});
        m.faces.push_back({a, c, d});
      } else {
        m.faces.push_back({a, b, d});
        m.faces.push_back({b, c, d});
      }
    }
  const std::vector<Vec3> vn = vertex_normals(m);
  double worst = 0, worst_area = 0;
  for (int j = 1; j + 1 < n; ++j) {
    const size_t v = static_cast<size_t>(at(4, j));
    const auto& p = m.positions[v];
    const double truth_y = p[1] / radius;
    worst = std::max(worst, std::abs(std::asin(vn[v][1]) - std::asin(truth_y)));
    // The area-weighted normal, for scale: what the shading used before.
    double s[3] = {0, 0, 0};
    for (const auto& f : m.faces)
      if (f[0] == static_cast<int32_t>(v) || f[1] == static_cast<int32_t>(v) || f[2] == static_cast<int32_t>(v)) {
        const auto &p0 = m.positions[static_cast<size_t>(f[0])], &p1 = m.positions[static_cast<size_t>(f[1])],
                   &p2 = m.positions[static_cast<size_t>(f[2])];
        const double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]}, e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
        s[0] += e1[1] * e2[2] - e1[2] * e2[1];
        s[1] += e1[2] * e2[0] - e1[0] * e2[2];
        s[2] += e1[0] * e2[1] - e1[1] * e2[0];
      }
    const double len = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    worst_area = std::max(worst_area, std::abs(std::asin(s[1] / len) - std::asin(truth_y)));
  }
  const double deg = 180.0 / 3.14159265358979;
  EXPECT_LT(worst * deg, 0.1) << "angle-weighted normal off the sphere's";
  EXPECT_GT(worst_area * deg, 0.5) << "the test's mesh should be one where area weights tilt the normal";
  // Unit length, and a vertex in no face gets zero.
  for (const auto& v : vn) EXPECT_NEAR(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), 1.0, 1e-5);
  m.positions.push_back({0.f, 0.f, 0.f});
  EXPECT_EQ(vertex_normals(m).back(), (Vec3{0.f, 0.f, 0.f}));
}

}  // namespace
}  // namespace hf::render
