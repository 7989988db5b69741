// The textured head renderer (the `render` verb, preview.png, the FID renders): the rasteriser's visibility, then
// per pixel a tangent-space normal from the normal map N, Lambert diffuse from the reflectance C (sRGB decoded to
// linear) and an energy-normalised Blinn-Phong lobe weighted by the specular map S, under two or three directional
// lights, in linear light, box-filtered over k x k samples and encoded to sRGB. Multi-threaded over rows; every
// pixel is computed on its own, so the bits do not depend on the thread count.
// Shading (linear, per light i of colour-free intensity I_i towards l_i; v towards the eye, h = normalize(l + v)):
//   rgb = ambient * C + sum_i I_i * max(0, n.l_i) * (C + S * (p + 8) / 8 * max(0, n.h)^p)
// (Lambert without the 1/pi, so the Blinn-Phong normalisation (p + 8) / (8 pi) loses its pi too).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "framework/core/tensor.h"
#include "framework/io/mesh/mesh.h"
#include "render/rasterizer.h"

namespace hf::render {

// A light fixed to the camera: `direction` towards the light in the camera's frame (x right, y up, z towards the
// viewer), so every view of a turntable is lit alike.
struct CameraLight {
  Vec3 direction{0.f, 0.f, 1.f};
  float intensity = 1.f;
};

struct LightRig {
  std::vector<CameraLight> lights;
  float ambient = 0.f;  // times C
};

// The presets of `render --light`: "studio" (key, fill and a rim from behind), "rim" (two rims behind the head, a weak
// front fill), "overcast" (a broad top light, a front fill, strong ambient). An unknown name is an error listing them.
LightRig light_preset(const std::string& name);
inline constexpr const char* kLightPresets[] = {"studio", "rim", "overcast"};

// The maps in UV space (row 0 = v 1), each at any resolution.
struct SurfaceMaps {
  Tensor reflectance;  // float32 [3, H, W], linear (already decoded from sRGB); required
  Tensor specular;     // float32 [1, H, W], linear weight; undefined: no specular
  Tensor normal;       // float32 [3, H, W], tangent-space n stored as (n + 1) / 2; undefined: the mesh's normals
};

struct TexturedSettings {
  int64_t width = 512, height = 512;
  Vec3 background{0.3f, 0.3f, 0.32f};  // sRGB-encoded
  int64_t supersample = 2;             // k x k samples per pixel, averaged in linear light
  float shininess = 48.f;              // Blinn-Phong exponent p (skin's broad lobe)
};

// sRGB-encoded float32 [3, height, width].
Tensor render_textured(const io::TriMesh& mesh, const Camera& camera, const LightRig& rig, const SurfaceMaps& maps,
                       const TexturedSettings& settings = {});

}  // namespace hf::render
