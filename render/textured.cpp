// The textured renderer (see textured.h).
#include "render/textured.h"

#include <algorithm>
#include <cmath>

#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/core/threads.h"
#include "framework/io/image/image.h"
#include "render/tangents.h"

namespace hf::render {

namespace {

struct Texture {
  std::vector<float> texels;  // [C, H, W]
  int64_t channels = 0, height = 0, width = 0;
  bool present() const { return !texels.empty(); }
  void sample(double u, double v, float* out) const { sample_bilinear(texels.data(), channels, height, width, u, v, out); }
};

Texture texture_of(const Tensor& t, int64_t channels, const char* what) {
  Texture out;
  if (!t.defined()) return out;
  HF_CHECK(t.dim() == 3 && t.size(0) == channels && t.size(1) > 0 && t.size(2) > 0, "render: the ", what,
           " map should be float32 [", channels, ", H, W], got ", t.describe());
  out.channels = channels;
  out.height = t.size(1);
  out.width = t.size(2);
  out.texels = t.to_vector<float>();
  return out;
}

}  // namespace

LightRig light_preset(const std::string& name) {
  LightRig rig;
  if (name == "studio") {
    rig.lights = {{normalized({-0.5f, 0.45f, 1.f}), 0.85f}, {normalized({0.7f, 0.1f, 1.f}), 0.3f},
                  {normalized({0.2f, 0.8f, -0.7f}), 0.35f}};
    rig.ambient = 0.12f;
  } else if (name == "rim") {
    rig.lights = {{normalized({-1.f, 0.3f, -0.6f}), 0.9f}, {normalized({1.f, 0.3f, -0.6f}), 0.9f},
                  {normalized({0.f, 0.2f, 1.f}), 0.2f}};
    rig.ambient = 0.06f;
  } else if (name == "overcast") {
    rig.lights = {{normalized({0.f, 1.f, 0.3f}), 0.5f}, {normalized({0.f, 0.f, 1.f}), 0.35f}};
    rig.ambient = 0.35f;
  } else {
    std::vector<std::string> names(std::begin(kLightPresets), std::end(kLightPresets));
    HF_FAIL("render: unknown light preset '", name, "' (expected one of: ", join(names, ", "), ")");
  }
  return rig;
}

Tensor render_textured(const io::TriMesh& mesh, const Camera& camera, const LightRig& rig, const SurfaceMaps& maps,
                       const TexturedSettings& settings) {
  HF_CHECK(settings.width > 0 && settings.height > 0, "render: image size must be positive, got ", settings.width, "x",
           settings.height);
  HF_CHECK(settings.supersample >= 1 && settings.supersample <= 8, "render: supersample must be in 1..8, got ",
           settings.supersample);
  HF_CHECK(settings.shininess >= 1.f, "render: shininess must be at least 1, got ", settings.shininess);
  HF_CHECK(mesh.has_uvs(), "render: the mesh has no UVs (a textured render needs per-corner UVs)");
  HF_CHECK(maps.reflectance.defined(), "render: no reflectance map C");
  const Texture C = texture_of(maps.reflectance, 3, "reflectance C");
  const Texture S = texture_of(maps.specular, 1, "specular S");
  const Texture N = texture_of(maps.normal, 3, "normal N");

  const int64_t k = settings.supersample, W = settings.width * k, H = settings.height * k;
  const Fragments frag = rasterize(mesh, camera, W, H);
  const std::vector<Vec3> vn = vertex_normals(mesh);
  const std::vector<Tangent> tangents = N.present() ? uv_tangents(mesh, vn) : std::vector<Tangent>{};
  const CameraBasis basis = camera_basis(camera);
  std::vector<Vec3> L;  // light directions in world space
  for (const CameraLight& l : rig.lights) {
    const Vec3 d = normalized(l.direction);
    L.push_back(normalized(add(add(scale(basis.right, d[0]), scale(basis.up, d[1])), scale(basis.back, d[2]))));
  }
  float background[3];
  for (int c = 0; c < 3; ++c) background[c] = static_cast<float>(io::srgb_to_linear(settings.background[static_cast<size_t>(c)]));
  const float p = settings.shininess, lobe_norm = (p + 8.f) / 8.f;

  Tensor linear = Tensor::empty({3, H, W}, DType::f32);
  float* o = linear.data<float>();
  parallel_for(H, [&](int64_t row) {
    for (int64_t col = 0; col < W; ++col) {
      const size_t at = static_cast<size_t>(row * W + col);
      const int32_t f = frag.face[at];
      if (f < 0) {
        for (int c = 0; c < 3; ++c) o[(c * H + row) * W + col] = background[c];
        continue;
      }
      const auto& t = mesh.faces[static_cast<size_t>(f)];
      const auto& tu = mesh.face_uvs[static_cast<size_t>(f)];
      const auto& b = frag.bary[at];
      Vec3 n{0.f, 0.f, 0.f}, pos{0.f, 0.f, 0.f};
      double u = 0, v = 0;
      for (int i = 0; i < 3; ++i) {
        n = add(n, scale(vn[static_cast<size_t>(t[i])], b[static_cast<size_t>(i)]));
        pos = add(pos, scale(mesh.positions[static_cast<size_t>(t[i])], b[static_cast<size_t>(i)]));
        u += b[static_cast<size_t>(i)] * mesh.uvs[static_cast<size_t>(tu[i])][0];
        v += b[static_cast<size_t>(i)] * mesh.uvs[static_cast<size_t>(tu[i])][1];
      }
      n = normalized(n);
      const Vec3 view = normalized(sub(camera.eye, pos));
      const bool flip = dot(n, view) < 0.f;  // two-sided: an open mesh shows its inside lit
      if (N.present()) {
        Vec3 tg{0.f, 0.f, 0.f};
        float w = 0.f;
        for (int i = 0; i < 3; ++i) {
          const Tangent& ti = tangents[static_cast<size_t>(tu[i])];
          tg = add(tg, scale(Vec3{ti[0], ti[1], ti[2]}, b[static_cast<size_t>(i)]));
          w += ti[3];
        }
        const Vec3 tangent = orthogonal_to(tg, n);
        const Vec3 bitangent = scale(cross(n, tangent), w < 0.f ? -1.f : 1.f);
        float e[3];
        N.sample(u, v, e);
        n = normalized(add(add(scale(tangent, 2.f * e[0] - 1.f), scale(bitangent, 2.f * e[1] - 1.f)),
                           scale(n, 2.f * e[2] - 1.f)));
      }
      if (flip) n = scale(n, -1.f);
      float albedo[3], spec = 0.f;
      C.sample(u, v, albedo);
      if (S.present()) S.sample(u, v, &spec);
      float rgb[3] = {rig.ambient * albedo[0], rig.ambient * albedo[1], rig.ambient * albedo[2]};
      for (size_t i = 0; i < L.size(); ++i) {
        const float ndl = dot(n, L[i]);
        if (ndl <= 0.f) continue;
        const Vec3 h = normalized(add(L[i], view));
        const float highlight = spec * lobe_norm * std::pow(std::max(0.f, dot(n, h)), p);
        const float I = rig.lights[i].intensity * ndl;
        for (int c = 0; c < 3; ++c) rgb[c] += I * (albedo[c] + highlight);
      }
      for (int c = 0; c < 3; ++c) o[(c * H + row) * W + col] = std::clamp(rgb[c], 0.f, 1.f);
    }
  });
  return downsample_box(linear, k, /*srgb_out=*/true);
}

}  // namespace hf::render
