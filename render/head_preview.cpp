#include "render/head_preview.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "render/rasterizer.h"

namespace hf::render {

Tensor head_preview(const io::TriMesh& head, int64_t size) {
  HF_CHECK(size >= 16, "head_preview: size ", size, " must be at least 16");
  HF_CHECK(!head.positions.empty(), "head_preview: the mesh has no vertices");
  Vec3 lo = head.positions[0], hi = lo;
  for (const auto& p : head.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const Vec3 centre{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  const float fov = 20.f;
  // The larger of height and width fills ~90 % of the frame, seen from in front of the depth extent.
  const float extent = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-6f});
  const float distance = 0.55f * extent / std::tan(fov / 2 * std::numbers::pi_v<float> / 180.f) + (hi[2] - lo[2]) / 2;
  RenderSettings rs;
  rs.width = rs.height = size;
  rs.supersample = 2;
  Light light;
  light.direction = {-0.4f, 0.5f, 1.f};
  std::vector<Tensor> views;
  for (const float yaw : {0.f, -40.f})
    views.push_back(render_mesh(head, orbit_camera(centre, distance, yaw, 5.f, fov), light, nullptr, rs));
  return hstack_images(views);
}

void write_head_preview(const std::filesystem::path& png, const io::TriMesh& head, int64_t size) {
  io::ImageWriteOptions w;
  w.tensor = io::ColorEncoding::srgb;
  w.file = io::ColorEncoding::srgb;
  io::write_image(png, head_preview(head, size), w);
}

}  // namespace hf::render
