// A tiny scan set made in code (see tiny_scan_set.h).
#include "tests/support/tiny_scan_set.h"

#include <cmath>

#include "framework/io/image/image.h"
#include "framework/io/mesh/mesh.h"

namespace hf::test {

namespace fs = std::filesystem;

data::HeadTemplate tiny_template(int n, int R) {
  data::HeadTemplate t;
  t.name = "tiny-grid";
  t.attribution = "made by the tests";
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const float u = static_cast<float>(x) / (n - 1), v = static_cast<float>(y) / (n - 1);
      // A bumpy sheet, 10 cm wide, so rigid alignment has a well-defined answer.
      t.mesh.positions.push_back({10.f * u - 5.f, 10.f * v - 5.f, 1.5f * std::sin(3.f * u) * std::cos(2.f * v)});
      t.mesh.uvs.push_back({u, v});
      t.vertex_part.push_back(static_cast<int32_t>((x * 8) / n));  // vertical bands cover all 8 parts when n >= 8
    }
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const int32_t a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      t.mesh.faces.push_back({a, b, d});
      t.mesh.faces.push_back({a, d, c});
    }
  t.mesh.face_uvs = t.mesh.faces;
  t.landmarks = {{"nose_tip", static_cast<int32_t>((n / 2) * n + n / 2)}, {"chin", 1}};
  t.masks = Tensor::zeros({5, R, R}, DType::u8);
  uint8_t* m = t.masks.data<uint8_t>();
  for (int c = 0; c < 5; ++c)
    for (int y = 0; y < R; ++y)
      for (int x = 0; x < R; ++x) {
        bool on = c == 0 ? (x > 0 && x < R - 1) : (y >= c * R / 6 && y < (c + 1) * R / 6);
        m[(c * R + y) * R + x] = on ? 1 : 0;
      }
  return t;
}

namespace {

// A smooth colour image with a per-subject tint and an edge, values in (0, 1).
Tensor colour_map(int R, int s, double gain = 1.0) {
  Tensor img = Tensor::empty({3, R, R});
  float* p = img.data<float>();
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < R; ++y)
      for (int x = 0; x < R; ++x) {
        double v = 0.35 + 0.15 * std::sin(0.3 * x + s + c) * std::cos(0.2 * y - c) + 0.05 * s / 6.0 + (x > R / 2 ? 0.1 : 0.0);
        v = std::min(0.98, std::max(0.02, v * gain));
        p[(c * R + y) * R + x] = static_cast<float>(v);
      }
  return img;
}

// Normals of the height field h = a sin(kx x) sin(ky y) stored as (n + 1) / 2.
Tensor normal_map(int R, int s) {
  Tensor img = Tensor::empty({3, R, R});
  float* p = img.data<float>();
  const double a = 0.3 + 0.05 * s, k = 2 * M_PI / R;
  for (int y = 0; y < R; ++y)
    for (int x = 0; x < R; ++x) {
      const double dx = a * k * std::cos(k * x) * std::sin(k * y), dy = a * k * std::sin(k * x) * std::cos(k * y);
      const double len = std::sqrt(dx * dx + dy * dy + 1);
      const double n[3] = {-dx / len, -dy / len, 1 / len};
      for (int c = 0; c < 3; ++c) p[(c * R + y) * R + x] = static_cast<float>((n[c] + 1) / 2);
    }
  return img;
}

Tensor grey_map(int R, int s) {
  Tensor img = Tensor::empty({1, R, R});
  float* p = img.data<float>();
  for (int i = 0; i < R * R; ++i) p[i] = static_cast<float>(0.2 + 0.1 * std::sin(0.1 * i + s));
  return img;
}

}  // namespace

data::ScanSet write_tiny_scan_set(const fs::path& dir, const TinyScanSetOptions& opt) {
  data::ScanSet set;
  set.root = dir;
  set.name = "tiny";
  set.synthetic = true;
  set.attribution = "tiny test set, CC0";
  set.tmpl = tiny_template(opt.grid, opt.mask_res);
  set.classes = {{"age", {"young", "adult", "old"}}, {"gender", {"female", "male"}}};
  if (opt.with_alpha) set.alphas = {0.5, 2.0};
  data::write_template_files(dir, set);
  const int R = opt.map_res;
  for (int s = 0; s < opt.subjects; ++s) {
    data::SubjectRecord r;
    r.id = "s" + std::to_string(1000 + s);
    r.labels = {{"age", set.classes[0].second[s % 3]}, {"gender", set.classes[1].second[s % 2]}};
    if (opt.with_splits) r.split = s % 3 == 2 ? "test" : "train";
    const fs::path sub = fs::path("subjects") / r.id;
    fs::create_directories(dir / sub);
    // The template rotated about z and y by a few degrees and shifted, with a small bulge.
    io::TriMesh m = set.tmpl.mesh;
    const double az = 0.1 * s, ay = -0.05 * s, cz = std::cos(az), sz = std::sin(az), cy = std::cos(ay), sy = std::sin(ay);
    for (auto& p : m.positions) {
      double x = p[0], y = p[1], z = p[2] + 0.05 * s * std::exp(-(x * x + y * y) / 10);
      double x1 = cz * x - sz * y, y1 = sz * x + cz * y;
      double x2 = cy * x1 + sy * z, z2 = -sy * x1 + cy * z;
      p = {static_cast<float>(x2 + 2.0 * s), static_cast<float>(y1 - 1.0), static_cast<float>(z2 + 0.5)};
    }
    r.mesh = sub / "mesh.obj";
    io::write_obj(dir / r.mesh, m);
    r.maps["C"] = sub / "C.png";
    io::write_image(dir / r.maps["C"], colour_map(R, s), {.tensor = io::ColorEncoding::srgb, .file = io::ColorEncoding::srgb});
    r.maps["S"] = sub / "S.png";
    io::write_image(dir / r.maps["S"], grey_map(R, s));
    r.maps["N"] = sub / "N.png";
    io::write_image(dir / r.maps["N"], normal_map(R, s));
    if (opt.with_M) {
      r.maps["M"] = sub / "M.png";
      io::write_image(dir / r.maps["M"], colour_map(R, s + 7));
    }
    if (opt.with_displacement) {
      r.maps["displacement"] = sub / "displacement.exr";
      io::write_image(dir / r.maps["displacement"], grey_map(R, s + 3));
    }
    for (double a : set.alphas) {
      const fs::path f = sub / ("C_alpha_" + std::to_string(a).substr(0, 4) + ".png");
      io::write_image(dir / f, colour_map(R, s, 1.0 / a), {.tensor = io::ColorEncoding::srgb, .file = io::ColorEncoding::srgb});
      r.C_alpha.emplace_back(a, f);
    }
    set.subjects.push_back(r);
  }
  data::write_manifest(dir, set);
  return set;
}

}  // namespace hf::test
