// A small deterministic software rasteriser for previews, figures and (later) the `render` verb and FID renders:
// perspective look-at camera, z-buffer, perspective-correct barycentrics, Lambert + ambient shading under one
// directional light, optional texture [3, H, W] sampled bilinearly through the mesh's per-corner UVs.
// Conventions: world units as the mesh (cm for templates), +y up; image row 0 is the top; pixel (r, c) has its centre
// at (c + 0.5, r + 0.5); a pixel centre on an edge shared by two triangles belongs to exactly one (top-left rule);
// equal depths resolve to the lower face index, so the result does not depend on the thread count.
// Triangles with a corner at or behind the near plane are skipped (no clipping): keep the camera outside the mesh.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "framework/core/tensor.h"
#include "framework/io/mesh/mesh.h"

namespace hf::render {

using Vec3 = std::array<float, 3>;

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

// Shaded image float32 [3, height, width]. `texture` (may be null) is float32 [3, H, W] and needs mesh UVs.
Tensor render_mesh(const io::TriMesh& mesh, const Camera& camera, const Light& light, const Tensor* texture,
                   const RenderSettings& settings = {});

// Images [3, H, W] of equal height side by side, in order, into one [3, H, sum W].
Tensor hstack_images(const std::vector<Tensor>& images);

}  // namespace hf::render
