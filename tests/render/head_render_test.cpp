// The textured renderer (render/textured.h, render/head_render.h): tangent-space normal mapping against the analytic
// Lambert term, the specular lobe's peak, a reference image of a known head, determinism across thread counts, and
// the bad inputs of a head folder.
#include "render/head_render.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include "framework/core/threads.h"
#include "framework/io/image/image.h"
#include "render/tangents.h"
#include "tests/support/expect_has.h"
#include "tests/support/fixtures.h"
#include "tests/support/source_root.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_head.h"

namespace hf::render {
namespace {

namespace fs = std::filesystem;

// The square [-1, 1]^2 in the plane z = 0 facing +z; UVs (0, 0) .. (1, 1) with u along +x (or -x when mirrored).
io::TriMesh quad(bool mirrored = false) {
  io::TriMesh m;
  m.positions = {{-1.f, -1.f, 0.f}, {1.f, -1.f, 0.f}, {1.f, 1.f, 0.f}, {-1.f, 1.f, 0.f}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  if (mirrored)
    m.uvs = {{1.f, 0.f}, {0.f, 0.f}, {0.f, 1.f}, {1.f, 1.f}};
  else
    m.uvs = {{0.f, 0.f}, {1.f, 0.f}, {1.f, 1.f}, {0.f, 1.f}};
  m.face_uvs = m.faces;
  return m;
}

Camera front_camera() {
  Camera c;
  c.eye = {0.f, 0.f, 3.f};
  c.fov_y_degrees = 40.f;
  return c;
}

Tensor constant_map(int64_t channels, int64_t n, std::vector<float> value) {
  std::vector<float> v;
  for (int64_t c = 0; c < channels; ++c) v.insert(v.end(), static_cast<size_t>(n * n), value[static_cast<size_t>(c)]);
  return Tensor::from_vector(v, {channels, n, n});
}

// A normal map holding the one tangent-space normal n, encoded (n + 1) / 2.
Tensor tilted_normals(const Vec3& n) { return constant_map(3, 4, {(n[0] + 1) / 2, (n[1] + 1) / 2, (n[2] + 1) / 2}); }

// The linear value of the centre pixel (33 x 33: its centre is on the optical axis), channel 0.
double centre_linear(const io::TriMesh& mesh, const LightRig& rig, const SurfaceMaps& maps) {
  TexturedSettings ts;
  ts.width = ts.height = 33;
  ts.supersample = 1;
  const Tensor img = render_textured(mesh, front_camera(), rig, maps, ts);
  return io::srgb_to_linear(img.to_double_vector()[16 * 33 + 16]);
}

TEST(HeadRender, TangentsOfAQuadFollowUAndV) {
  const io::TriMesh m = quad();
  const std::vector<Tangent> t = uv_tangents(m, vertex_normals(m));
  for (const Tangent& x : t) {
    EXPECT_NEAR(x[0], 1.f, 1e-6);
    EXPECT_NEAR(x[1], 0.f, 1e-6);
    EXPECT_EQ(x[3], 1.f);
  }
  const io::TriMesh mm = quad(/*mirrored=*/true);
  for (const Tangent& x : uv_tangents(mm, vertex_normals(mm))) {
    EXPECT_NEAR(x[0], -1.f, 1e-6);  // u runs along -x
    EXPECT_EQ(x[3], -1.f);          // v still up: a mirrored frame
  }
}

TEST(HeadRender, NormalMapTiltsTheLambertTermAsExpected) {
  // Albedo 0.5 (linear), one light at 30 degrees towards the camera's right (+x, the quad's +u), no ambient: the
  // centre pixel is 0.5 cos(angle between the mapped normal and the light).
  const float a = 30.f * std::numbers::pi_v<float> / 180.f;
  LightRig rig;
  rig.lights = {{{std::sin(a), 0.f, std::cos(a)}, 1.f}};
  SurfaceMaps maps;
  maps.reflectance = constant_map(3, 4, {0.5f, 0.5f, 0.5f});
  const double tol = 2e-3;  // 16-bit-like rounding of (n + 1) / 2 is not involved: the tensor is exact
  maps.normal = tilted_normals({0.f, 0.f, 1.f});
  EXPECT_NEAR(centre_linear(quad(), rig, maps), 0.5 * std::cos(a), tol);
  maps.normal = tilted_normals({std::sin(a), 0.f, std::cos(a)});  // towards +u: faces the light
  EXPECT_NEAR(centre_linear(quad(), rig, maps), 0.5, tol);
  maps.normal = tilted_normals({-std::sin(a), 0.f, std::cos(a)});  // away: 60 degrees from it
  EXPECT_NEAR(centre_linear(quad(), rig, maps), 0.5 * std::cos(2 * a), tol);
  // Mirrored UVs: +u runs along -x, so the same map now tilts away from the light.
  maps.normal = tilted_normals({std::sin(a), 0.f, std::cos(a)});
  EXPECT_NEAR(centre_linear(quad(/*mirrored=*/true), rig, maps), 0.5 * std::cos(2 * a), tol);
  // y is +v, upwards in the image (the OpenGL convention): a light from above meets a normal tilted up.
  rig.lights = {{{0.f, std::sin(a), std::cos(a)}, 1.f}};
  maps.normal = tilted_normals({0.f, std::sin(a), std::cos(a)});
  EXPECT_NEAR(centre_linear(quad(), rig, maps), 0.5, tol);
  maps.normal = tilted_normals({0.f, -std::sin(a), std::cos(a)});
  EXPECT_NEAR(centre_linear(quad(), rig, maps), 0.5 * std::cos(2 * a), tol);
}

TEST(HeadRender, SpecularLobePeaksAtSTimesItsNormalisation) {
  // Black albedo, a light behind the camera: at the centre h = n, so the value is S (p + 8) / 8; S = 0 gives black.
  LightRig rig;
  rig.lights = {{{0.f, 0.f, 1.f}, 1.f}};
  SurfaceMaps maps;
  maps.reflectance = constant_map(3, 4, {0.f, 0.f, 0.f});
  maps.specular = constant_map(1, 4, {0.1f});
  const double p = TexturedSettings{}.shininess;
  EXPECT_NEAR(centre_linear(quad(), rig, maps), 0.1 * (p + 8) / 8, 2e-3);
  maps.specular = constant_map(1, 4, {0.f});
  EXPECT_NEAR(centre_linear(quad(), rig, maps), 0.0, 1e-6);
}

class HeadRenderFolder : public test::TempDirTest {};

// The reference: the test head, front view, studio light, 48 x 48 (tests/fixtures/render/sphere_front_studio.png).
// HEADFORGE_UPDATE_FIXTURES=1 rewrites it (after a deliberate change of the shading; look at the new picture).
TEST_F(HeadRenderFolder, KnownHeadMatchesTheReferenceImage) {
  test::write_test_head(dir_);
  HeadRenderOptions o;
  o.width = o.height = 48;
  const Tensor img = render_head_folder(dir_, o);
  const fs::path ref = test::source_root() / "tests/fixtures/render/sphere_front_studio.png";
  if (std::getenv("HEADFORGE_UPDATE_FIXTURES")) {
    io::ImageWriteOptions w;
    w.tensor = w.file = io::ColorEncoding::srgb;
    io::write_image(ref, img, w);
  }
  io::ImageReadOptions r;
  r.file = r.tensor = io::ColorEncoding::srgb;
  const std::vector<double> want = io::read_image(ref, r).to_double_vector(), got = img.to_double_vector();
  ASSERT_EQ(want.size(), got.size());
  double worst = 0;
  for (size_t i = 0; i < got.size(); ++i) worst = std::max(worst, std::fabs(want[i] - got[i]));
  EXPECT_LE(worst, 1.5 / 255) << "the render differs from " << ref << " by " << worst * 255 << "/255";
  // The head is in the picture and the background around it.
  EXPECT_NEAR(got[0], 0.3, 1e-6);
}

TEST_F(HeadRenderFolder, SameBitsForAnyThreadCount) {
  test::write_test_head(dir_);
  HeadRenderOptions o;
  o.width = o.height = 40;
  o.view = "three-quarter";
  const int before = num_threads();
  std::vector<std::vector<float>> images;
  for (const int t : {1, 2, 3}) {
    set_num_threads(t);
    images.push_back(render_head_folder(dir_, o).to_vector<float>());
  }
  set_num_threads(before);
  EXPECT_EQ(images[0], images[1]);
  EXPECT_EQ(images[0], images[2]);
}

TEST_F(HeadRenderFolder, TurntableIsAStripOfViews) {
  test::write_test_head(dir_);
  HeadRenderOptions o;
  o.width = 24;
  o.height = 20;
  o.turntable = 3;
  const Tensor strip = render_head_folder(dir_, o);
  EXPECT_EQ(strip.shape(), (Shape{3, 20, 72}));
  // The first view is the front view.
  o.turntable = 0;
  const std::vector<float> front = render_head_folder(dir_, o).to_vector<float>(), s = strip.to_vector<float>();
  for (int64_t r = 0; r < 20; ++r)
    for (int64_t c = 0; c < 24; ++c) ASSERT_EQ(s[static_cast<size_t>(r * 72 + c)], front[static_cast<size_t>(r * 24 + c)]);
}

TEST_F(HeadRenderFolder, NormalAndSpecularMapsChangeThePicture) {
  test::TestHead plain;
  plain.normal = plain.specular = false;
  test::write_test_head(dir_ / "plain", plain);
  test::write_test_head(dir_ / "full");
  HeadRenderOptions o;
  o.width = o.height = 32;
  const std::vector<float> a = render_head_folder(dir_ / "plain", o).to_vector<float>();
  const std::vector<float> b = render_head_folder(dir_ / "full", o).to_vector<float>();
  double diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff += std::fabs(a[i] - b[i]);
  EXPECT_GT(diff / static_cast<double>(a.size()), 1e-3);
}

TEST_F(HeadRenderFolder, BadInputsAreNamed) {
  const auto fails_with = [&](const fs::path& d, const std::string& what, HeadRenderOptions o = {}) {
    o.width = o.height = 16;
    try {
      render_head_folder(d, o);
      ADD_FAILURE() << "no error for " << d << " (expected: " << what << ")";
    } catch (const Error& e) {
      EXPECT_HAS(e.what(), what);
    }
  };
  fails_with(dir_ / "nowhere", "is not a head folder: no such folder");
  fs::create_directories(dir_ / "empty");
  fails_with(dir_ / "empty", "is not a head folder: no mesh.obj");
  test::write_test_head(dir_ / "h");
  fs::remove(dir_ / "h/maps/reflectance_C.png");
  fails_with(dir_ / "h", "is not a head folder: no maps/reflectance_C.png");
  test::write_test_head(dir_ / "h");
  io::write_image(dir_ / "h/maps/reflectance_C.png", Tensor::full({3, 8, 16}, 0.5));
  fails_with(dir_ / "h", "reflectance_C.png");
  io::write_image(dir_ / "h/maps/reflectance_C.png", Tensor::full({1, 8, 8}, 0.5));
  fails_with(dir_ / "h", "reflectance_C.png");
  test::write_test_head(dir_ / "h");
  io::write_image(dir_ / "h/maps/specular_S.png", Tensor::full({3, 8, 8}, 0.5));
  fails_with(dir_ / "h", "specular_S.png");
  test::write_test_head(dir_ / "h");
  io::write_image(dir_ / "h/maps/normal_N.png", Tensor::full({3, 8, 4}, 0.5));
  fails_with(dir_ / "h", "normal_N.png");
  test::write_test_head(dir_ / "h");
  std::ofstream(dir_ / "h/maps/normal_N.png") << "not a png";
  fails_with(dir_ / "h", "normal_N.png");
  test::write_test_head(dir_ / "h");
  std::ofstream(dir_ / "h/head.yaml") << "attribution: [unclosed\n";
  fails_with(dir_ / "h", "head.yaml");
  std::ofstream(dir_ / "h/head.yaml") << "attribution: {a: 1}\n";
  fails_with(dir_ / "h", "head.yaml: attribution should be a string");
  test::write_test_head(dir_ / "h");
  io::TriMesh no_uv = test::uv_sphere(8, 4, 1.f);
  no_uv.uvs.clear();
  no_uv.face_uvs.clear();
  io::write_obj(dir_ / "h/mesh.obj", no_uv);
  fails_with(dir_ / "h", "has no UVs");
  test::write_test_head(dir_ / "h");
  HeadRenderOptions o;
  o.view = "top";
  fails_with(dir_ / "h", "unknown view 'top'", o);
  o = {};
  o.light = "disco";
  fails_with(dir_ / "h", "unknown light preset 'disco'", o);
}

}  // namespace
}  // namespace hf::render
