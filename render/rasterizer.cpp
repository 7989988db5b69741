// Software rasteriser (see rasterizer.h): the triangle walk of framework/geometry (edge functions, top-left rule),
// perspective-correct barycentrics (interpolating attributes / w), a z-buffer per row band; Lambert shading as in
// any textbook (e.g. Shirley & Marschner, Fundamentals of Computer Graphics, ch. 8-10).
#include "render/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "framework/core/error.h"
#include "framework/core/threads.h"
#include "framework/geometry/triangle_walk.h"
#include "framework/io/image/image.h"

namespace hf::render {

namespace {

// Camera basis: right, up, back (the camera looks along -back).
struct View {
  Vec3 eye, right, up, back;
  float focal;  // cot(fov/2): NDC y per unit of y/z
};

View make_view(const Camera& c) {
  const CameraBasis b = camera_basis(c);
  HF_CHECK(c.fov_y_degrees > 0.f && c.fov_y_degrees < 179.f, "render camera: fov_y_degrees must be in (0, 179), got ",
           c.fov_y_degrees);
  return View{c.eye, b.right, b.up, b.back, 1.f / std::tan(c.fov_y_degrees * 0.5f * std::numbers::pi_v<float> / 180.f)};
}

}  // namespace

CameraBasis camera_basis(const Camera& c) {
  CameraBasis v;
  v.back = normalized(sub(c.eye, c.target));
  HF_CHECK(dot(v.back, v.back) > 0.f, "render camera: eye and target coincide at (", c.eye[0], ", ", c.eye[1], ", ",
           c.eye[2], ")");
  v.right = normalized(cross(c.up, v.back));
  HF_CHECK(dot(v.right, v.right) > 0.f, "render camera: the up vector is parallel to the viewing direction");
  v.up = cross(v.back, v.right);
  return v;
}

namespace {

constexpr int64_t kBandRows = 8;  // rows per parallel work item

}  // namespace

Camera orbit_camera(const Vec3& target, float distance, float yaw_degrees, float pitch_degrees, float fov_y_degrees) {
  const float yaw = yaw_degrees * std::numbers::pi_v<float> / 180.f, pitch = pitch_degrees * std::numbers::pi_v<float> / 180.f;
  Camera c;
  c.target = target;
  c.eye = {target[0] + distance * std::cos(pitch) * std::sin(yaw), target[1] + distance * std::sin(pitch),
           target[2] + distance * std::cos(pitch) * std::cos(yaw)};
  c.fov_y_degrees = fov_y_degrees;
  return c;
}

int64_t Fragments::covered_pixels() const {
  return std::count_if(face.begin(), face.end(), [](int32_t f) { return f >= 0; });
}

Fragments rasterize(const io::TriMesh& mesh, const Camera& camera, int64_t width, int64_t height) {
  HF_CHECK(width > 0 && height > 0, "render: image size must be positive, got ", width, "x", height);
  io::validate_mesh(mesh, "render mesh");
  const View view = make_view(camera);
  const double aspect = static_cast<double>(width) / static_cast<double>(height);
  // Project every vertex: screen x, y (pixels), view depth z (> 0 in front of the camera).
  const int64_t V = mesh.num_vertices(), F = mesh.num_faces();
  std::vector<double> sx(static_cast<size_t>(V)), sy(static_cast<size_t>(V)), sz(static_cast<size_t>(V));
  for (int64_t i = 0; i < V; ++i) {
    const Vec3 d = sub(mesh.positions[static_cast<size_t>(i)], view.eye);
    const double x = dot(d, view.right), y = dot(d, view.up), z = -dot(d, view.back);
    sz[static_cast<size_t>(i)] = z;
    const double zz = std::max(z, 1e-12);
    sx[static_cast<size_t>(i)] = (x * view.focal / (zz * aspect) + 1.0) * 0.5 * width;
    sy[static_cast<size_t>(i)] = (1.0 - y * view.focal / zz) * 0.5 * height;
  }
  // Bin the triangles by row band (serially, in face order, so each band sees its triangles in index order).
  const int64_t bands = (height + kBandRows - 1) / kBandRows;
  std::vector<std::vector<int32_t>> band_faces(static_cast<size_t>(bands));
  for (int64_t f = 0; f < F; ++f) {
    const auto& t = mesh.faces[static_cast<size_t>(f)];
    bool in_front = true;
    double y0 = std::numeric_limits<double>::infinity(), y1 = -y0;
    for (int k = 0; k < 3; ++k) {
      in_front = in_front && sz[static_cast<size_t>(t[k])] > camera.near_plane;
      y0 = std::min(y0, sy[static_cast<size_t>(t[k])]);
      y1 = std::max(y1, sy[static_cast<size_t>(t[k])]);
    }
    if (!in_front) continue;
    const int64_t r0 = std::max<int64_t>(0, geometry::first_cell(y0));
    const int64_t r1 = std::min<int64_t>(height - 1, geometry::last_cell(y1));
    for (int64_t b = r0 / kBandRows; r0 <= r1 && b <= r1 / kBandRows; ++b)
      band_faces[static_cast<size_t>(b)].push_back(static_cast<int32_t>(f));
  }
  Fragments out;
  out.width = width;
  out.height = height;
  const size_t n = static_cast<size_t>(width * height);
  out.face.assign(n, -1);
  out.bary.assign(n, {0.f, 0.f, 0.f});
  out.depth.assign(n, std::numeric_limits<float>::infinity());
  parallel_for(bands, [&](int64_t b) {
    const int64_t row_lo = b * kBandRows, row_hi = std::min(height, row_lo + kBandRows) - 1;
    for (const int32_t f : band_faces[static_cast<size_t>(b)]) {
      const auto& t = mesh.faces[static_cast<size_t>(f)];
      std::array<double, 3> x, y, z;
      for (int k = 0; k < 3; ++k) {
        x[k] = sx[static_cast<size_t>(t[k])];
        y[k] = sy[static_cast<size_t>(t[k])];
        z[k] = sz[static_cast<size_t>(t[k])];
      }
      const geometry::CellWindow band{row_lo, row_hi, 0, width - 1};
      // Both facings are drawn.
      geometry::walk_triangle(x, y, band, [&](int64_t row, int64_t col, const std::array<double, 3>& weight,
                                              const std::array<int, 3>& corner) {
        // Screen-space weights -> perspective-correct weights (divide by each corner's depth, renormalise).
        double p[3], psum = 0;
        for (int k = 0; k < 3; ++k) {
          p[k] = weight[static_cast<size_t>(k)] / z[static_cast<size_t>(corner[k])];
          psum += p[k];
        }
        const double depth = 1.0 / psum;
        const size_t at = static_cast<size_t>(row * width + col);
        if (!(depth < out.depth[at])) return;  // ties keep the earlier (lower-index) face
        out.depth[at] = static_cast<float>(depth);
        out.face[at] = f;
        std::array<float, 3> bc{};
        for (int k = 0; k < 3; ++k) bc[static_cast<size_t>(corner[k])] = static_cast<float>(p[k] / psum);
        out.bary[at] = bc;
      });
    }
  });
  return out;
}

// Thürmer and Wüthrich (1998): each face counts by its angle at the vertex, so a quad split towards a vertex weighs as
// much as one split away from it (area weights count it twice and tilt the normal along a column of such quads, a
// line in shading; issue 18).
std::vector<Vec3> vertex_normals(const io::TriMesh& mesh) {
  std::vector<Vec3> vn(mesh.positions.size(), Vec3{0.f, 0.f, 0.f});
  for (const auto& t : mesh.faces) {
    const Vec3 p[3] = {mesh.positions[static_cast<size_t>(t[0])], mesh.positions[static_cast<size_t>(t[1])],
                       mesh.positions[static_cast<size_t>(t[2])]};
    const Vec3 n = normalized(cross(sub(p[1], p[0]), sub(p[2], p[0])));
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = normalized(sub(p[(k + 1) % 3], p[k])), e2 = normalized(sub(p[(k + 2) % 3], p[k]));
      const float angle = std::acos(std::clamp(dot(e1, e2), -1.f, 1.f));
      for (int d = 0; d < 3; ++d) vn[static_cast<size_t>(t[k])][static_cast<size_t>(d)] += angle * n[static_cast<size_t>(d)];
    }
  }
  for (auto& n : vn) n = normalized(n);
  return vn;
}

Tensor render_mesh(const io::TriMesh& mesh, const Camera& camera, const Light& light, const Tensor* texture,
                   const RenderSettings& settings) {
  HF_CHECK(settings.supersample >= 1 && settings.supersample <= 16, "render: supersample must be in 1..16, got ",
           settings.supersample);
  if (settings.supersample > 1) {
    // Render k times larger in linear light, then box-filter each k x k block and encode.
    const int64_t k = settings.supersample, W = settings.width, H = settings.height;
    RenderSettings big = settings;
    big.supersample = 1;
    big.width = W * k;
    big.height = H * k;
    big.output_srgb = false;
    for (int c = 0; c < 3; ++c)
      if (settings.output_srgb) big.background[static_cast<size_t>(c)] = static_cast<float>(io::srgb_to_linear(settings.background[static_cast<size_t>(c)]));
    return downsample_box(render_mesh(mesh, camera, light, texture, big), k, settings.output_srgb);
  }
  const int64_t W = settings.width, H = settings.height, V = mesh.num_vertices();
  std::vector<double> texels;  // linear albedo, [3, TH, TW]
  int64_t TH = 0, TW = 0;
  if (texture) {
    HF_CHECK(mesh.has_uvs(), "render: a texture was given but the mesh has no UVs");
    HF_CHECK(texture->dim() == 3 && texture->size(0) == 3 && texture->size(1) > 0 && texture->size(2) > 0,
             "render: the texture should be float32 [3, H, W], got ", texture->describe());
    TH = texture->size(1);
    TW = texture->size(2);
    texels = texture->to_double_vector();
    if (settings.texture_srgb)
      for (double& t : texels) t = io::srgb_to_linear(std::clamp(t, 0.0, 1.0));
  }
  std::vector<float> vcol;
  if (!texture && settings.vertex_colors.defined()) {
    HF_CHECK(settings.vertex_colors.dim() == 2 && settings.vertex_colors.size(0) == V && settings.vertex_colors.size(1) == 3,
             "render: vertex_colors should be [", V, ", 3], got ", settings.vertex_colors.describe());
    for (double c : settings.vertex_colors.to_double_vector()) vcol.push_back(static_cast<float>(c));
  }
  const Fragments frag = rasterize(mesh, camera, W, H);
  const int64_t F = mesh.num_faces();
  std::vector<Vec3> fn(static_cast<size_t>(F));
  for (int64_t f = 0; f < F; ++f) {
    const auto& t = mesh.faces[static_cast<size_t>(f)];
    fn[static_cast<size_t>(f)] =
        normalized(cross(sub(mesh.positions[static_cast<size_t>(t[1])], mesh.positions[static_cast<size_t>(t[0])]),
                         sub(mesh.positions[static_cast<size_t>(t[2])], mesh.positions[static_cast<size_t>(t[0])])));
  }
  const std::vector<Vec3> vn = vertex_normals(mesh);
  const Vec3 L = normalized(light.direction);
  const View view = make_view(camera);
  Tensor img = Tensor::empty({3, H, W}, DType::f32);
  float* o = img.data<float>();
  const double* tp = texels.empty() ? nullptr : texels.data();
  parallel_for(H, [&](int64_t row) {
    for (int64_t col = 0; col < W; ++col) {
      const size_t at = static_cast<size_t>(row * W + col);
      const int32_t f = frag.face[at];
      if (f < 0) {
        for (int c = 0; c < 3; ++c) o[(c * H + row) * W + col] = settings.background[static_cast<size_t>(c)];
        continue;
      }
      const auto& t = mesh.faces[static_cast<size_t>(f)];
      const auto& b = frag.bary[at];
      Vec3 n = fn[static_cast<size_t>(f)];
      if (settings.smooth_normals) {
        Vec3 s{0.f, 0.f, 0.f};
        for (int k = 0; k < 3; ++k)
          for (int d = 0; d < 3; ++d) s[static_cast<size_t>(d)] += b[static_cast<size_t>(k)] * vn[static_cast<size_t>(t[k])][static_cast<size_t>(d)];
        n = normalized(s);
      }
      // Two-sided: a normal facing away from the camera is flipped (open meshes show their inside lit).
      Vec3 p{0.f, 0.f, 0.f};
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d) p[static_cast<size_t>(d)] += b[static_cast<size_t>(k)] * mesh.positions[static_cast<size_t>(t[k])][static_cast<size_t>(d)];
      if (dot(n, sub(view.eye, p)) < 0.f) n = {-n[0], -n[1], -n[2]};
      const float shade = light.ambient + light.intensity * std::max(0.f, dot(n, L));
      float albedo[3] = {settings.base_color[0], settings.base_color[1], settings.base_color[2]};
      if (tp) {
        const auto& fu = mesh.face_uvs[static_cast<size_t>(f)];
        double u = 0, v = 0;
        for (int k = 0; k < 3; ++k) {
          u += b[static_cast<size_t>(k)] * mesh.uvs[static_cast<size_t>(fu[k])][0];
          v += b[static_cast<size_t>(k)] * mesh.uvs[static_cast<size_t>(fu[k])][1];
        }
        sample_bilinear(tp, 3, TH, TW, u, v, albedo);
      } else if (!vcol.empty()) {
        for (int c = 0; c < 3; ++c)
          albedo[c] = b[0] * vcol[static_cast<size_t>(t[0] * 3 + c)] + b[1] * vcol[static_cast<size_t>(t[1] * 3 + c)] +
                      b[2] * vcol[static_cast<size_t>(t[2] * 3 + c)];
      }
      for (int c = 0; c < 3; ++c) {
        const float lin = std::clamp(albedo[c] * shade, 0.f, 1.f);
        o[(c * H + row) * W + col] = settings.output_srgb ? static_cast<float>(io::linear_to_srgb(lin)) : lin;
      }
    }
  });
  return img;
}

Tensor downsample_box(const Tensor& linear, int64_t k, bool srgb_out) {
  HF_CHECK(k >= 1 && linear.dim() == 3 && linear.size(0) == 3 && linear.size(1) % k == 0 && linear.size(2) % k == 0,
           "downsample_box: expected [3, k H, k W] with k = ", k, ", got ", linear.describe());
  const int64_t H = linear.size(1) / k, W = linear.size(2) / k;
  const std::vector<float> hv = linear.to_vector<float>();
  const float* h = hv.data();
  Tensor out = Tensor::empty({3, H, W}, DType::f32);
  float* o = out.data<float>();
  parallel_for(H, [&](int64_t r) {
    for (int64_t c = 0; c < 3; ++c)
      for (int64_t x = 0; x < W; ++x) {
        double sum = 0;
        for (int64_t dy = 0; dy < k; ++dy)
          for (int64_t dx = 0; dx < k; ++dx) sum += h[(c * H * k + r * k + dy) * W * k + x * k + dx];
        const double lin = sum / static_cast<double>(k * k);
        o[(c * H + r) * W + x] = static_cast<float>(srgb_out ? io::linear_to_srgb(lin) : lin);
      }
  });
  return out;
}

Tensor hstack_images(const std::vector<Tensor>& images) {
  HF_CHECK(!images.empty(), "hstack_images: no images");
  const int64_t H = images[0].size(1);
  int64_t W = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    HF_CHECK(images[i].dim() == 3 && images[i].size(0) == 3 && images[i].size(1) == H, "hstack_images: image ", i,
             " should be [3, ", H, ", W], got ", images[i].describe());
    W += images[i].size(2);
  }
  Tensor out = Tensor::empty({3, H, W}, DType::f32);
  float* o = out.data<float>();
  int64_t x0 = 0;
  for (const Tensor& im : images) {
    const std::vector<double> s = im.to_double_vector();
    const int64_t w = im.size(2);
    for (int64_t ch = 0; ch < 3; ++ch)
      for (int64_t r = 0; r < H; ++r)
        for (int64_t x = 0; x < w; ++x) o[(ch * H + r) * W + x0 + x] = static_cast<float>(s[static_cast<size_t>((ch * H + r) * w + x)]);
    x0 += w;
  }
  return out;
}

}  // namespace hf::render
