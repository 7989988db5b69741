// A small deterministic software rasteriser for previews, figures and (later) the `render` verb and FID renders:
// perspective look-at camera, z-buffer, perspective-correct barycentrics, Lambert + ambient shading under one
// directional light, optional texture [3, H, W] sampled bilinearly through the mesh's per-corner UVs.
// Conventions: world units as the mesh (cm for templates), +y up; image row 0 is the top; pixel (r, c) has its centre
// at (c + 0.5, r + 0.5); a pixel centre on an edge shared by two triangles belongs to exactly one (top-left rule);
// equal depths resolve to the lower face index, so the result does not depend on the thread count.
// Triangles with a corner at or behind the near plane are skipped (no clipping): keep the camera outside the mesh.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "framework/core/tensor.h"
#include "framework/io/mesh/mesh.h"
#include "render/vec3.h"

namespace hf::render {

struct Camera {
  Vec3 eye{0.f, 0.f, 60.f};
  Vec3 target{0.f, 0.f, 0.f};
  Vec3 up{0.f, 1.f, 0.f};
  float fov_y_degrees = 30.f;  // vertical field of view
  float near_plane = 0.1f;
};

// A camera on a sphere of radius `distance` around `target`: yaw about +y (0 looks at the face along -z, i.e. from +z;
// positive yaw moves the camera towards +x), pitch up from the horizontal, both in degrees.
Camera orbit_camera(const Vec3& target, float distance, float yaw_degrees, float pitch_degrees, float fov_y_degrees = 30.f);

struct Light {
  Vec3 direction{0.3f, 0.4f, 1.f};  // towards the light (normalised internally)
  float intensity = 0.8f;           // linear scale of the Lambert term
  float ambient = 0.25f;            // linear ambient term
};

struct RenderSettings {
  int64_t width = 256, height = 256;
  Vec3 background{1.f, 1.f, 1.f};    // in the output encoding
  Vec3 base_color{0.75f, 0.62f, 0.55f};  // linear albedo without texture or vertex colours
  bool texture_srgb = true;          // the texture holds sRGB-encoded values (decoded to linear before shading)
  bool output_srgb = true;           // encode the shaded linear result to sRGB (for viewing)
  bool smooth_normals = true;        // interpolate angle-weighted vertex normals; false: flat face normals
  Tensor vertex_colors;              // optional float32 [V, 3] linear albedo per vertex (ignored with a texture)
  int64_t supersample = 1;           // k > 1: shade k x k samples per pixel and average them in linear light
};

// Per-pixel visibility: which triangle covers each pixel centre and where inside it.
struct Fragments {
  int64_t width = 0, height = 0;
  std::vector<int32_t> face;               // [H*W], -1 for background
  std::vector<std::array<float, 3>> bary;  // [H*W] perspective-correct barycentrics of the face's corners
  std::vector<float> depth;                // [H*W] view-space distance along the viewing axis (+inf for background)
  int64_t covered_pixels() const;
};

// Unit vertex normals, angle-weighted (the shading's smooth normals); a vertex in no face gets (0, 0, 0).
std::vector<Vec3> vertex_normals(const io::TriMesh& mesh);

// Visibility only (z-buffer), parallel over bands of rows.
Fragments rasterize(const io::TriMesh& mesh, const Camera& camera, int64_t width, int64_t height);

// The camera's orthonormal frame in world space: right, up, and back (the camera looks along -back).
struct CameraBasis {
  Vec3 right, up, back;
};
CameraBasis camera_basis(const Camera& camera);

// Bilinear lookup of a channels-first texture [channels, th, tw] at (u, v), clamped to the edge; texel centres at
// ((c + 0.5) / tw, 1 - (r + 0.5) / th) (v up, image row 0 at the top). Writes `channels` values to `out`.
template <typename T>
void sample_bilinear(const T* texels, int64_t channels, int64_t th, int64_t tw, double u, double v, float* out) {
  const double x = std::clamp(u * static_cast<double>(tw) - 0.5, 0.0, static_cast<double>(tw - 1));
  const double y = std::clamp((1.0 - v) * static_cast<double>(th) - 0.5, 0.0, static_cast<double>(th - 1));
  const int64_t x0 = static_cast<int64_t>(x), y0 = static_cast<int64_t>(y);
  const int64_t x1 = std::min(x0 + 1, tw - 1), y1 = std::min(y0 + 1, th - 1);
  const double fx = x - static_cast<double>(x0), fy = y - static_cast<double>(y0);
  for (int64_t c = 0; c < channels; ++c) {
    const T* ch = texels + c * th * tw;
    out[c] = static_cast<float>((1 - fy) * ((1 - fx) * ch[y0 * tw + x0] + fx * ch[y0 * tw + x1]) +
                                fy * ((1 - fx) * ch[y1 * tw + x0] + fx * ch[y1 * tw + x1]));
  }
}

// The mean of each k x k block of a linear-light image [3, k H, k W] -> [3, H, W], sRGB-encoded when `srgb_out`.
Tensor downsample_box(const Tensor& linear, int64_t k, bool srgb_out);

// Shaded image float32 [3, height, width]. `texture` (may be null) is float32 [3, H, W] and needs mesh UVs.
Tensor render_mesh(const io::TriMesh& mesh, const Camera& camera, const Light& light, const Tensor* texture,
                   const RenderSettings& settings = {});

// Images [3, H, W] of equal height side by side, in order, into one [3, H, sum W].
Tensor hstack_images(const std::vector<Tensor>& images);

}  // namespace hf::render
