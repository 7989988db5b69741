// Frankot-Chellappa integration and spectral normals (spec §10.17): a known height field's normals integrate back
// to the field (up to a constant); normals of a tilted plane; finite-difference normals of a smooth bump.
#include "datasets/prepare/frankot_chellappa.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/op_check.h"

namespace hf::data {
namespace {

Tensor bumps(int64_t H, int64_t W) {
  Tensor h = Tensor::empty({1, H, W});
  float* p = h.data<float>();
  for (int64_t r = 0; r < H; ++r)
    for (int64_t c = 0; c < W; ++c) {
      const double x = (c + 0.5) / W, y = (r + 0.5) / H;
      p[r * W + c] = static_cast<float>(0.02 * std::exp(-((x - 0.3) * (x - 0.3) + (y - 0.6) * (y - 0.6)) / 0.01) -
                                        0.01 * std::exp(-((x - 0.7) * (x - 0.7) + (y - 0.3) * (y - 0.3)) / 0.02) + 0.005 * x * y);
    }
  return h;
}

// Max |a - mean(a) - (b - mean(b))| over the field.
double max_diff_up_to_constant(const Tensor& a, const Tensor& b) {
  auto x = a.to_vector<float>(), y = b.to_vector<float>();
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= x.size(), my /= y.size();
  double m = 0;
  for (size_t i = 0; i < x.size(); ++i) m = std::max(m, std::fabs((x[i] - mx) - (y[i] - my)));
  return m;
}

TEST(FrankotChellappa, RoundTripRecoversTheHeightField) {
  for (auto [H, W] : {std::pair<int64_t, int64_t>{32, 32}, {24, 40}}) {
    const Tensor h = bumps(H, W);
    const double texel = 0.05;
    const Tensor n = spectral_normals(h, texel);
    const Tensor back = frankot_chellappa(n, texel);
    ASSERT_EQ(back.shape(), h.shape());
    EXPECT_LT(max_diff_up_to_constant(back, h), 1e-5) << H << "x" << W;
  }
}

TEST(FrankotChellappa, NormalsAreUnitAndFollowTheConvention) {
  // h rises with x (columns) and with y upwards (towards row 0): n = (-a, -b, 1) / len.
  const int64_t H = 16, W = 16;
  Tensor h = Tensor::empty({1, H, W});
  float* p = h.data<float>();
  const double texel = 0.1, a = 0.3, b = 0.2;
  for (int64_t r = 0; r < H; ++r)
    for (int64_t c = 0; c < W; ++c) p[r * W + c] = static_cast<float>(a * c * texel + b * (H - 1 - r) * texel);
  auto n = spectral_normals(h, texel).to_vector<float>();
  const int64_t i = 8 * W + 8;  // away from the mirror junction, where the spectral derivative of a ramp rings
  const double len = std::sqrt(a * a + b * b + 1);
  EXPECT_NEAR(n[i], -a / len, 0.05);
  EXPECT_NEAR(n[H * W + i], -b / len, 0.05);
  EXPECT_NEAR(n[2 * H * W + i], 1 / len, 0.02);
  for (int64_t k = 0; k < H * W; ++k)
    EXPECT_NEAR(n[k] * n[k] + n[H * W + k] * n[H * W + k] + n[2 * H * W + k] * n[2 * H * W + k], 1.0, 1e-5);
}

TEST(FrankotChellappa, IntegratesFiniteDifferenceNormals) {
  // Normals by central differences (as synth makes them) integrate to the field within a small error.
  const int64_t H = 64, W = 64;
  const double texel = 0.02;
  const Tensor h = bumps(H, W);
  auto hv = h.to_vector<float>();
  Tensor n = Tensor::empty({3, H, W});
  float* o = n.data<float>();
  for (int64_t r = 0; r < H; ++r)
    for (int64_t c = 0; c < W; ++c) {
      const int64_t c0 = std::max<int64_t>(c - 1, 0), c1 = std::min<int64_t>(c + 1, W - 1);
      const int64_t r0 = std::max<int64_t>(r - 1, 0), r1 = std::min<int64_t>(r + 1, H - 1);
      const double dx = (hv[r * W + c1] - hv[r * W + c0]) / ((c1 - c0) * texel);
      const double dy = (hv[r0 * W + c] - hv[r1 * W + c]) / ((r1 - r0) * texel);  // upwards
      const double len = std::sqrt(dx * dx + dy * dy + 1);
      o[r * W + c] = static_cast<float>(-dx / len);
      o[H * W + r * W + c] = static_cast<float>(-dy / len);
      o[2 * H * W + r * W + c] = static_cast<float>(1 / len);
    }
  const Tensor back = frankot_chellappa(n, texel);
  EXPECT_LT(max_diff_up_to_constant(back, h), 0.05 * 0.03);  // under 5% of the field's range
}

TEST(FrankotChellappa, RefusesBadInput) {
  test::expect_error([] { frankot_chellappa(Tensor::zeros({1, 4, 4}), 1.0); }, {"frankot_chellappa", "[3, H, W]"});
  test::expect_error([] { spectral_normals(Tensor::zeros({1, 4, 4}), 0.0); }, {"spectral_normals", "positive"});
}

}  // namespace
}  // namespace hf::data
