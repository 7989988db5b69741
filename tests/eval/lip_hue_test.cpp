// Table 3's pieces (spec §9.3): the HSV baseline's Ceres fit recovers a known (ΔH, ΔS, ΔV), hue wraps and S, V
// clamp, the lips' circular hue error, and the ITA neighbours.
#include <gtest/gtest.h>

#include <cmath>

#include "datasets/skin/colour.h"
#include "eval/hsv_baseline.h"
#include "eval/lip_hue.h"
#include "framework/core/error.h"
#include "framework/core/rng.h"

namespace hf::eval {
namespace {

constexpr int64_t kR = 16;

// A skin-like map: hue near orange, S and V well inside (0, 1) so a small offset clamps nothing.
Tensor skin_map(uint64_t seed) {
  Generator gen(seed, 0);
  std::vector<float> hsv(static_cast<size_t>(3 * kR * kR));
  for (int64_t i = 0; i < kR * kR; ++i) {
    hsv[static_cast<size_t>(i)] = static_cast<float>(0.05 + 0.03 * gen.uniform());
    hsv[static_cast<size_t>(kR * kR + i)] = static_cast<float>(0.3 + 0.3 * gen.uniform());
    hsv[static_cast<size_t>(2 * kR * kR + i)] = static_cast<float>(0.45 + 0.3 * gen.uniform());
  }
  return data::hsv_to_rgb_map(Tensor::from_vector<float>(hsv, {3, kR, kR}));
}

Tensor full_mask() { return Tensor::full({kR, kR}, 1.0, DType::u8); }

TEST(HsvBaseline, FitRecoversAKnownOffset) {
  const Tensor src = skin_map(3);
  const Tensor mask = full_mask();
  for (const HsvOffset known : {HsvOffset{0.02, 0.08, -0.1}, HsvOffset{-0.03, -0.05, 0.12}}) {
    const Tensor tgt = apply_hsv_offset(src, known);
    const HsvFit fit = fit_hsv_offset(src, mask, data::mean_lab_of_map(tgt, mask));
    EXPECT_NEAR(fit.offset.hue, known.hue, 1e-4);
    EXPECT_NEAR(fit.offset.saturation, known.saturation, 1e-4);
    EXPECT_NEAR(fit.offset.value, known.value, 1e-4);
    EXPECT_LT(fit.residual_lab, 1e-4);
  }
}

TEST(HsvBaseline, HueWrapsAndSaturationAndValueClamp) {
  const Tensor red = data::hsv_to_rgb_map(Tensor::from_vector<float>({0.98f, 0.9f, 0.95f}, {3, 1, 1}));
  const Tensor moved = data::rgb_to_hsv_map(apply_hsv_offset(red, {0.05, 0.3, 0.3}));
  const std::vector<float> h = moved.to_vector<float>();
  EXPECT_NEAR(h[0], 0.03, 1e-5);
  EXPECT_NEAR(h[1], 1.0, 1e-6);
  EXPECT_NEAR(h[2], 1.0, 1e-6);
  EXPECT_THROW(fit_hsv_offset(red, Tensor::zeros({1, 1}, DType::u8), {50, 0, 0}), Error);
}

TEST(LipHue, CircularHueErrorOverTheMask) {
  // Hues 0.95 and 0.05 are 0.1 apart around the circle; a texel outside the mask does not count.
  const Tensor a = data::hsv_to_rgb_map(Tensor::from_vector<float>({0.95f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f}, {3, 1, 2}));
  const Tensor b = data::hsv_to_rgb_map(Tensor::from_vector<float>({0.05f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f}, {3, 1, 2}));
  const Tensor m = Tensor::from_vector<uint8_t>({1, 0}, {1, 2});
  EXPECT_NEAR(lip_hue_error(a, b, m), 0.1, 1e-5);
  EXPECT_NEAR(lip_hue_error(a, a, m), 0.0, 1e-9);
  EXPECT_THROW(lip_hue_error(a, b, Tensor::zeros({1, 2}, DType::u8)), Error);
}

TEST(LipHue, NearestByItaDistance) {
  const std::vector<double> itas{40, 10, 31, 29, -5, 30};
  EXPECT_EQ(nearest_by_ita(30, itas, 3), (std::vector<int64_t>{5, 2, 3}));  // 31 and 29 tie: the lower index first
  EXPECT_EQ(nearest_by_ita(0, itas, 10).size(), itas.size());
}

}  // namespace
}  // namespace hf::eval
