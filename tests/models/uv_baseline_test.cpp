// The UV-space baseline's geometry encoding (spec §8; models/uv_baseline/position_map.h): a position map rasterised
// from known vertices reads back those vertices, a vertex with two UVs (a seam duplicate) takes the mean of its two
// samples, and the encoding's mean and scale put the maps in [-1, 1].
#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/error.h"
#include "framework/io/mesh/mesh.h"
#include "framework/ops/ops.h"
#include "models/uv_baseline/position_map.h"

namespace hf::uv_baseline {
namespace {

// A unit square split into two triangles, each in its own UV chart: vertices 0 and 2 lie on the seam and have two
// UVs each. Within each chart the positions are affine in UV.
io::TriMesh seam_square() {
  io::TriMesh m;
  m.positions = {{0.f, 0.f, 0.f}, {1.f, 0.f, 0.5f}, {1.f, 1.f, 1.f}, {0.f, 1.f, 0.5f}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  m.uvs = {{0.05f, 0.1f}, {0.45f, 0.1f}, {0.45f, 0.9f}, {0.55f, 0.1f}, {0.95f, 0.9f}, {0.55f, 0.9f}};
  m.face_uvs = {{0, 1, 2}, {3, 4, 5}};
  return m;
}

Tensor vertices_of(const io::TriMesh& m, float dz = 0.f) {
  std::vector<float> v;
  for (const auto& p : m.positions) v.insert(v.end(), {p[0] * 10.f + 3.f, p[1] * 10.f - 2.f, p[2] * 10.f + dz});
  return Tensor::from_vector<float>(v, {1, m.num_vertices(), 3});
}

TEST(UvBaselinePositionMap, ReadsBackTheVerticesItWasMadeFrom) {
  const io::TriMesh m = seam_square();
  const Tensor v = vertices_of(m);
  const PositionEncoding enc = fit_position_encoding(v);
  for (int64_t res : {32, 64}) {  // at 16^2 the charts, 0.1 apart, are within two texels
    const Tensor maps = position_maps(m, v, enc, res);
    ASSERT_EQ(maps.size(0), 1);
    ASSERT_EQ(maps.size(1), 3);
    ASSERT_EQ(maps.size(3), res);
    const Tensor back = read_vertices(select(maps, 0, 0).contiguous_copy(), m, enc);
    const std::vector<float> want = v.to_vector<float>(), got = back.to_vector<float>();
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-4) << "res " << res << " value " << i;
  }
}

TEST(UvBaselinePositionMap, SeamDuplicatesAreAveraged) {
  const io::TriMesh m = seam_square();
  const Tensor v = vertices_of(m);
  const PositionEncoding enc = fit_position_encoding(v);
  const int64_t R = 32;
  // The left chart's texels (extension included) raised by d, the right chart's lowered by d.
  std::vector<float> map = position_maps(m, v, enc, R).to_vector<float>();
  const float d = 0.1f;
  for (int64_t a = 0; a < 3; ++a)
    for (int64_t r = 0; r < R; ++r)
      for (int64_t c = 0; c < R; ++c) map[static_cast<size_t>((a * R + r) * R + c)] += c < R / 2 ? d : -d;
  const std::vector<float> got = read_vertices(Tensor::from_vector<float>(map, {3, R, R}), m, enc).to_vector<float>();
  const std::vector<float> want = v.to_vector<float>();
  const float shift = d * enc.scale;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(got[0 * 3 + a], want[0 * 3 + a], 1e-4) << a;          // seam: (+d - d) / 2
    EXPECT_NEAR(got[2 * 3 + a], want[2 * 3 + a], 1e-4) << a;          // seam
    EXPECT_NEAR(got[1 * 3 + a], want[1 * 3 + a] + shift, 1e-4) << a;  // left chart only
    EXPECT_NEAR(got[3 * 3 + a], want[3 * 3 + a] - shift, 1e-4) << a;  // right chart only
  }
}

TEST(UvBaselinePositionMap, EncodingIsTheMeanAndTheLargestDeviation) {
  const io::TriMesh m = seam_square();
  std::vector<float> both = vertices_of(m).to_vector<float>();
  const std::vector<float> lifted = vertices_of(m, 4.f).to_vector<float>();
  both.insert(both.end(), lifted.begin(), lifted.end());
  const Tensor v = Tensor::from_vector<float>(both, {2, 4, 3});
  const PositionEncoding enc = fit_position_encoding(v);
  // x in {3, 13}, y in {-2, 8}, z in {0, 5, 10} and {4, 9, 14}: means 8, 3, 7; the largest deviation 7 (z = 0, 14).
  EXPECT_NEAR(enc.mean[0], 8.f, 1e-5);
  EXPECT_NEAR(enc.mean[1], 3.f, 1e-5);
  EXPECT_NEAR(enc.mean[2], 7.f, 1e-5);
  EXPECT_NEAR(enc.scale, 7.f, 1e-5);
  const Tensor maps = position_maps(m, v, enc, 32);
  for (int64_t s = 0; s < 2; ++s) {
    const std::vector<float> got = read_vertices(select(maps, 0, s).contiguous_copy(), m, enc).to_vector<float>();
    for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], both[static_cast<size_t>(s) * 12 + i], 1e-4);
  }
}

TEST(UvBaselinePositionMap, BadShapesAreNamed) {
  const io::TriMesh m = seam_square();
  EXPECT_THROW(position_maps(m, Tensor::zeros({1, 5, 3}), PositionEncoding{}, 16), Error);
  EXPECT_THROW(read_vertices(Tensor::zeros({4, 16, 16}), m, PositionEncoding{}), Error);
}

}  // namespace
}  // namespace hf::uv_baseline
