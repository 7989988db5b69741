#include "tests/support/test_head.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <vector>

#include "framework/io/image/image.h"

namespace hf::test {

namespace fs = std::filesystem;

io::TriMesh uv_sphere(int64_t nlon, int64_t nlat, float radius) {
  io::TriMesh m;
  const float pi = std::numbers::pi_v<float>;
  const auto ring = [&](int64_t i, int64_t j) { return static_cast<int32_t>(1 + (i - 1) * nlon + j % nlon); };
  m.positions.push_back({0.f, radius, 0.f});
  for (int64_t i = 1; i < nlat; ++i)
    for (int64_t j = 0; j < nlon; ++j) {
      const float theta = pi * static_cast<float>(i) / static_cast<float>(nlat);
      const float phi = 2.f * pi * static_cast<float>(j) / static_cast<float>(nlon) - pi;  // -pi: the back
      m.positions.push_back({radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta),
                             radius * std::sin(theta) * std::cos(phi)});
    }
  const int32_t south = static_cast<int32_t>(m.positions.size());
  m.positions.push_back({0.f, -radius, 0.f});
  // UVs: a (nlon + 1)-column grid on the rings (the seam column twice), one UV per pole triangle.
  const auto ring_uv = [&](int64_t i, int64_t j) { return static_cast<int32_t>((i - 1) * (nlon + 1) + j); };
  for (int64_t i = 1; i < nlat; ++i)
    for (int64_t j = 0; j <= nlon; ++j)
      m.uvs.push_back({static_cast<float>(j) / static_cast<float>(nlon), 1.f - static_cast<float>(i) / static_cast<float>(nlat)});
  for (int64_t j = 0; j < nlon; ++j) {
    const int32_t north_uv = static_cast<int32_t>(m.uvs.size());
    m.uvs.push_back({(static_cast<float>(j) + 0.5f) / static_cast<float>(nlon), 1.f});
    const int32_t south_uv = static_cast<int32_t>(m.uvs.size());
    m.uvs.push_back({(static_cast<float>(j) + 0.5f) / static_cast<float>(nlon), 0.f});
    // Counter-clockwise seen from outside.
    m.faces.push_back({0, ring(1, j), ring(1, j + 1)});
    m.face_uvs.push_back({north_uv, ring_uv(1, j), ring_uv(1, j + 1)});
    for (int64_t i = 1; i + 1 < nlat; ++i) {
      m.faces.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.face_uvs.push_back({ring_uv(i, j), ring_uv(i + 1, j), ring_uv(i + 1, j + 1)});
      m.faces.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
      m.face_uvs.push_back({ring_uv(i, j), ring_uv(i + 1, j + 1), ring_uv(i, j + 1)});
    }
    m.faces.push_back({ring(nlat - 1, j), south, ring(nlat - 1, j + 1)});
    m.face_uvs.push_back({ring_uv(nlat - 1, j), south_uv, ring_uv(nlat - 1, j + 1)});
  }
  return m;
}

Tensor test_reflectance(int64_t n) {
  std::vector<float> v(static_cast<size_t>(3 * n * n));
  const float a[3] = {0.85f, 0.65f, 0.55f}, b[3] = {0.55f, 0.38f, 0.30f};
  for (int64_t r = 0; r < n; ++r)
    for (int64_t c = 0; c < n; ++c) {
      const bool odd = ((r * 8 / n) + (c * 8 / n)) % 2 == 1;
      for (int64_t k = 0; k < 3; ++k) v[static_cast<size_t>((k * n + r) * n + c)] = odd ? b[k] : a[k];
    }
  return Tensor::from_vector(v, {3, n, n});
}

Tensor test_specular(int64_t n) {
  std::vector<float> v(static_cast<size_t>(n * n));
  for (int64_t r = 0; r < n; ++r)
    for (int64_t c = 0; c < n; ++c) v[static_cast<size_t>(r * n + c)] = 0.5f * static_cast<float>(c) / static_cast<float>(n - 1);
  return Tensor::from_vector(v, {1, n, n});
}

Tensor test_normal(int64_t n) {
  std::vector<float> v(static_cast<size_t>(3 * n * n));
  for (int64_t r = 0; r < n; ++r)
    for (int64_t c = 0; c < n; ++c) {
      const float u = (static_cast<float>(c) + 0.5f) / static_cast<float>(n);
      const float x = 0.4f * std::sin(2.f * std::numbers::pi_v<float> * 6.f * u), z = 1.f;
      const float len = std::sqrt(x * x + z * z);
      const float e[3] = {x / len, 0.f, z / len};
      for (int64_t k = 0; k < 3; ++k) v[static_cast<size_t>((k * n + r) * n + c)] = (e[k] + 1.f) / 2.f;
    }
  return Tensor::from_vector(v, {3, n, n});
}

void write_test_head(const fs::path& dir, const TestHead& head) {
  fs::create_directories(dir / "maps");
  io::write_obj(dir / "mesh.obj", uv_sphere(24, 12, 10.f));
  io::ImageWriteOptions colour;
  colour.tensor = colour.file = io::ColorEncoding::srgb;
  io::write_image(dir / "maps" / "reflectance_C.png", test_reflectance(head.map_size), colour);
  io::ImageWriteOptions data;
  data.format = io::PixelFormat::uint16;
  if (head.specular) io::write_image(dir / "maps" / "specular_S.png", test_specular(head.map_size), data);
  if (head.normal) io::write_image(dir / "maps" / "normal_N.png", test_normal(head.map_size), data);
  std::ofstream yaml(dir / "head.yaml");
  yaml << "format: headforge-head\n";
  if (!head.attribution.empty()) yaml << "attribution: \"" << head.attribution << "\"\n";
}

}  // namespace hf::test
