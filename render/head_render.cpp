#include "render/head_render.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/io/image/image.h"

namespace hf::render {

float view_yaw(const std::string& view) {
  if (view == "front") return 0.f;
  if (view == "three-quarter") return -40.f;
  if (view == "profile") return -90.f;
  if (view == "back") return 180.f;
  std::vector<std::string> names(std::begin(kHeadViews), std::end(kHeadViews));
  HF_FAIL("render: unknown view '", view, "' (expected one of: ", join(names, ", "), ")");
}

Camera head_camera(const io::TriMesh& mesh, float yaw_degrees, int64_t width, int64_t height) {
  HF_CHECK(!mesh.positions.empty(), "render: the mesh has no vertices");
  Vec3 lo = mesh.positions[0], hi = lo;
  for (const auto& p : mesh.positions)
    for (size_t k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const Vec3 centre{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  // The radius about the vertical axis, so every yaw sees the same extent.
  float radius = 0.f;
  for (const auto& p : mesh.positions)
    radius = std::max(radius, std::hypot(p[0] - centre[0], p[2] - centre[2]));
  const float half_height = std::max((hi[1] - lo[1]) / 2, 1e-6f), fov = 20.f;
  const float tan_half = std::tan(fov / 2 * std::numbers::pi_v<float> / 180.f);
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  // The nearest depth (distance - radius) sees 1.1 x the half extents within the frame.
  const float distance = radius + 1.1f * std::max(half_height, radius / aspect) / tan_half;
  return orbit_camera(centre, distance, yaw_degrees, 5.f, fov);
}

Tensor render_head(const io::TriMesh& mesh, const SurfaceMaps& maps, const HeadRenderOptions& options) {
  HF_CHECK(options.width >= 8 && options.height >= 8 && options.width <= 8192 && options.height <= 8192,
           "render: size must be 8..8192 pixels a side, got ", options.width, "x", options.height);
  HF_CHECK(options.turntable >= 0 && options.turntable <= 72, "render: turntable must be 1..72 views, got ",
           options.turntable);
  HF_CHECK(options.turntable * options.width <= io::kMaxImageSide, "render: a turntable of ", options.turntable,
           " views of width ", options.width, " is wider than ", io::kMaxImageSide, " pixels");
  const LightRig rig = light_preset(options.light);
  TexturedSettings ts;
  ts.width = options.width;
  ts.height = options.height;
  ts.supersample = options.supersample;
  if (options.turntable == 0)
    return render_textured(mesh, head_camera(mesh, view_yaw(options.view), options.width, options.height), rig, maps, ts);
  std::vector<Tensor> views;
  for (int64_t i = 0; i < options.turntable; ++i) {
    const float yaw = 360.f * static_cast<float>(i) / static_cast<float>(options.turntable);
    views.push_back(render_textured(mesh, head_camera(mesh, yaw, options.width, options.height), rig, maps, ts));
  }
  return hstack_images(views);
}

Tensor render_head_folder(const std::filesystem::path& dir, const HeadRenderOptions& options) {
  light_preset(options.light);  // a bad name fails before any file is read
  if (options.turntable == 0) view_yaw(options.view);
  const HeadFolder head = open_head_folder(dir);
  return render_head(head.mesh, read_surface_maps(head), options);
}

void write_head_render(const std::filesystem::path& dir, const std::filesystem::path& png,
                       const HeadRenderOptions& options) {
  io::ImageWriteOptions w;
  w.tensor = io::ColorEncoding::srgb;
  w.file = io::ColorEncoding::srgb;
  w.format = io::PixelFormat::uint8;
  io::write_image(png, render_head_folder(dir, options), w);
}

}  // namespace hf::render
