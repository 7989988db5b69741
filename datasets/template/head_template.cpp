#include "datasets/template/head_template.h"

#include "framework/core/sha256.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "framework/core/error.h"
#include "framework/core/strings.h"

namespace hf::data {

const std::vector<std::string>& part_names() {
  static const std::vector<std::string> names = {"cheeks", "chin", "ears", "eyes", "forehead", "lips", "nose", "rest_of_head"};
  return names;
}

int32_t part_index(const std::string& name, const std::string& what) {
  const std::vector<std::string>& parts = part_names();
  const auto it = std::find(parts.begin(), parts.end(), name);
  HF_CHECK(it != parts.end(), what, " '", name, "': unknown part; the parts are ", join(parts));
  return static_cast<int32_t>(it - parts.begin());
}

const std::vector<std::string>& mask_names() {
  static const std::vector<std::string> names = {"skin", "lips", "eyes", "brows", "beard"};
  return names;
}

const std::vector<std::string>& landmark_names() {
  static const std::vector<std::string> names = {"eye_outer_right", "eye_inner_right", "eye_inner_left", "eye_outer_left",
                                                 "nose_tip",        "mouth_right",     "mouth_left",     "chin",
                                                 "ear_top_right",   "ear_top_left"};
  return names;
}

int32_t HeadTemplate::landmark(const std::string& want) const {
  for (const auto& [n, v] : landmarks)
    if (n == want) return v;
  std::ostringstream known;
  for (size_t i = 0; i < landmarks.size(); ++i) known << (i ? ", " : "") << landmarks[i].first;
  HF_FAIL("template '", name, "': no landmark '", want, "' (it has: ", landmarks.empty() ? "none" : known.str(), ")");
}

bool HeadTemplate::landmark_position(const std::string& want, std::array<float, 3>& out) const {
  for (const auto& [n, v] : landmarks)
    if (n == want && v >= 0 && v < num_vertices()) {
      out = mesh.positions[static_cast<size_t>(v)];
      return true;
    }
  return false;
}

namespace {

// The template's digest: vectors added with their lengths, so concatenations of different splits differ.
class VectorHash {
 public:
  template <typename T>
  void add_vector(const std::vector<T>& v) {
    const uint64_t n = v.size();
    h_.add(&n, sizeof n);
    if (n) h_.add(v.data(), n * sizeof(T));
  }
  void add(const void* p, size_t n) { h_.add(p, n); }
  std::string hex() { return h_.hex(); }

 private:
  Sha256 h_;
};

}  // namespace

std::string template_hash(const HeadTemplate& t) {
  VectorHash h;
  const uint64_t v = static_cast<uint64_t>(t.mesh.num_vertices());
  h.add(&v, sizeof v);
  h.add_vector(t.mesh.faces);
  h.add_vector(t.mesh.uvs);
  h.add_vector(t.mesh.face_uvs);
  h.add_vector(t.vertex_part);
  return h.hex();
}

void validate_template(const HeadTemplate& t, const std::string& what) {
  io::validate_mesh(t.mesh, what + " mesh");
  const int64_t V = t.mesh.num_vertices();
  HF_CHECK(t.mesh.has_uvs(), what, ": the mesh has no UVs (a template needs one UV atlas)");
  for (size_t i = 0; i < t.mesh.uvs.size(); ++i) {
    const auto& uv = t.mesh.uvs[i];
    HF_CHECK(uv[0] >= 0.f && uv[0] <= 1.f && uv[1] >= 0.f && uv[1] <= 1.f, what, ": UV ", i, " = (", uv[0], ", ", uv[1],
             ") lies outside [0, 1]");
  }
  HF_CHECK(static_cast<int64_t>(t.vertex_part.size()) == V, what, ": ", t.vertex_part.size(), " part labels for ", V,
           " vertices");
  const int32_t P = static_cast<int32_t>(part_names().size());
  for (size_t i = 0; i < t.vertex_part.size(); ++i)
    HF_CHECK(t.vertex_part[i] >= 0 && t.vertex_part[i] < P, what, ": vertex ", i, " has part label ", t.vertex_part[i],
             " (expected 0..", P - 1, ")");
  for (const auto& [n, idx] : t.landmarks)
    HF_CHECK(idx >= 0 && idx < V, what, ": landmark '", n, "' = vertex ", idx, ", outside 0..", V - 1);
  HF_CHECK(t.masks.defined(), what, ": no UV masks");
  HF_CHECK(t.masks.dtype() == DType::u8 && t.masks.dim() == 3 && t.masks.size(0) == static_cast<int64_t>(mask_names().size()) &&
               t.masks.size(1) == t.masks.size(2),
           what, ": UV masks should be uint8 [", mask_names().size(), ", R, R], got ", t.masks.describe());
  if (t.identity_basis.defined())
    HF_CHECK(t.identity_basis.dtype() == DType::f32 && t.identity_basis.dim() == 3 && t.identity_basis.size(1) == V &&
                 t.identity_basis.size(2) == 3,
             what, ": identity basis should be float32 [K, ", V, ", 3], got ", t.identity_basis.describe());
}

Tensor masks_at(const HeadTemplate& t, int64_t res) {
  HF_CHECK(t.masks.defined() && t.masks.dim() == 3, "template '", t.name, "': no UV masks");
  HF_CHECK(res > 0, "masks_at: resolution must be positive, got ", res);
  const int64_t C = t.masks.size(0), R = t.masks.size(1);
  Tensor src = t.masks.contiguous_copy();
  const uint8_t* s = src.data<uint8_t>();
  Tensor out = Tensor::zeros({C, res, res}, DType::u8);
  uint8_t* o = out.data<uint8_t>();
  // Box filter: each output texel averages the source area it covers (partial texels weighted), then >= 0.5.
  const double scale = static_cast<double>(R) / static_cast<double>(res);
  for (int64_t c = 0; c < C; ++c)
    for (int64_t y = 0; y < res; ++y) {
      const double y0 = y * scale, y1 = (y + 1) * scale;
      for (int64_t x = 0; x < res; ++x) {
        const double x0 = x * scale, x1 = (x + 1) * scale;
        double sum = 0, area = 0;
        for (int64_t sy = static_cast<int64_t>(y0); sy < std::min<int64_t>(R, static_cast<int64_t>(std::ceil(y1))); ++sy) {
          const double wy = std::min<double>(sy + 1, y1) - std::max<double>(sy, y0);
          for (int64_t sx = static_cast<int64_t>(x0); sx < std::min<int64_t>(R, static_cast<int64_t>(std::ceil(x1))); ++sx) {
            const double w = wy * (std::min<double>(sx + 1, x1) - std::max<double>(sx, x0));
            sum += w * (s[(c * R + sy) * R + sx] ? 1.0 : 0.0);
            area += w;
          }
        }
        o[(c * res + y) * res + x] = (area > 0 && sum >= 0.5 * area) ? 1 : 0;
      }
    }
  return out;
}

}  // namespace hf::data
