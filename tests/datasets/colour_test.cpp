// Colour science: CIELAB against published values, ITA and its categories (spec §9.3), HSV.
#include "datasets/skin/colour.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/error.h"
#include "tests/support/op_check.h"

namespace hf::data {
namespace {

void expect_lab(const Lab& got, const Lab& want, double tol) {
  EXPECT_NEAR(got[0], want[0], tol);
  EXPECT_NEAR(got[1], want[1], tol);
  EXPECT_NEAR(got[2], want[2], tol);
}

TEST(Colour, SrgbWhiteAndBlackAreLabExtremes) {
  expect_lab(srgb_to_lab({1.0, 1.0, 1.0}), {100.0, 0.0, 0.0}, 1e-3);
  expect_lab(srgb_to_lab({0.0, 0.0, 0.0}), {0.0, 0.0, 0.0}, 1e-9);
}

TEST(Colour, SrgbPrimariesMatchPublishedLab) {
  // sRGB primaries in CIELAB (D65), as tabulated by B. Lindbloom's calculator and colour-science.
  expect_lab(srgb_to_lab({1.0, 0.0, 0.0}), {53.2408, 80.0925, 67.2032}, 0.01);
  expect_lab(srgb_to_lab({0.0, 1.0, 0.0}), {87.7347, -86.1827, 83.1793}, 0.01);
  expect_lab(srgb_to_lab({0.0, 0.0, 1.0}), {32.2970, 79.1875, -107.8602}, 0.01);
  // Mid grey: sRGB 0.5 decodes to 0.21404, L* = 116 * 0.21404^(1/3) - 16.
  EXPECT_NEAR(srgb_to_lab({0.5, 0.5, 0.5})[0], 53.3890, 0.01);
}

TEST(Colour, ConversionsRoundTrip) {
  const Rgb rgb = {0.3, 0.6, 0.1};
  const Rgb back = xyz_to_linear_srgb(linear_srgb_to_xyz(rgb));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], rgb[k], 1e-6);
  const Xyz xyz = {0.2, 0.3, 0.004};  // includes the linear segment of f for Z
  const Xyz again = lab_to_xyz(xyz_to_lab(xyz));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(again[k], xyz[k], 1e-12);
  for (double v : {0.0, 0.002, 0.04, 0.5, 1.0}) EXPECT_NEAR(srgb_decode(srgb_encode(v)), v, 1e-12);
}

TEST(Colour, ItaIsPlainArctanWithGuard) {
  EXPECT_NEAR(ita_degrees(50.0, 10.0), 0.0, 1e-12);
  EXPECT_NEAR(ita_degrees(60.0, 10.0), 45.0, 1e-12);
  EXPECT_NEAR(ita_degrees(40.0, 10.0), -45.0, 1e-12);
  // Plain arctan, not atan2: a negative b* does not swing the angle past +-90.
  EXPECT_NEAR(ita_degrees(60.0, -10.0), -45.0, 1e-12);
  EXPECT_EQ(ita_degrees(70.0, 0.0), 90.0);
  EXPECT_EQ(ita_degrees(30.0, 0.0), -90.0);
  EXPECT_EQ(ita_degrees(50.0, 0.0), 0.0);
  EXPECT_TRUE(std::isfinite(ita_degrees(70.0, 1e-300)));
}

TEST(Colour, ItaCategoriesFollowSpecBands) {
  EXPECT_EQ(ita_category(70.0), "very light");
  EXPECT_EQ(ita_category(55.0), "light");
  EXPECT_EQ(ita_category(41.5), "light");
  EXPECT_EQ(ita_category(41.0), "intermediate");
  EXPECT_EQ(ita_category(30.0), "intermediate");
  EXPECT_EQ(ita_category(20.0), "tan");
  EXPECT_EQ(ita_category(0.0), "brown");
  EXPECT_EQ(ita_category(-30.0), "dark");
  EXPECT_EQ(ita_category(-60.0), "dark");
  EXPECT_EQ(ita_category_of(-29.9), ItaCategory::brown);
}

TEST(Colour, ItaOfMapUsesMaskedMeanLab) {
  // Left half light skin, right half dark; the mask picks one half at a time.
  const int64_t h = 4, w = 6;
  const Rgb light = {0.85, 0.70, 0.60}, dark = {0.30, 0.18, 0.12};
  std::vector<float> c(3 * h * w);
  std::vector<uint8_t> left(h * w), right(h * w);
  for (int64_t y = 0; y < h; ++y)
    for (int64_t x = 0; x < w; ++x) {
      const bool is_left = x < w / 2;
      const Rgb& v = is_left ? light : dark;
      for (int k = 0; k < 3; ++k) c[k * h * w + y * w + x] = float(v[k]);
      left[y * w + x] = is_left;
      right[y * w + x] = !is_left;
    }
  const Tensor C = Tensor::from_vector(c, {3, h, w});
  const auto ita_of = [](const Rgb& s) {
    const Rgb f = {double(float(s[0])), double(float(s[1])), double(float(s[2]))};
    const Lab lab = srgb_to_lab(f);
    return ita_degrees(lab[0], lab[2]);
  };
  EXPECT_NEAR(ita_of_map(C, Tensor::from_vector(left, {h, w})), ita_of(light), 1e-5);
  EXPECT_NEAR(ita_of_map(C, Tensor::from_vector(right, {h, w})), ita_of(dark), 1e-5);
  const Lab all = mean_lab_of_map(C);
  const Lab a = srgb_to_lab(light), b = srgb_to_lab(dark);
  EXPECT_NEAR(all[0], 0.5 * (a[0] + b[0]), 1e-4);
  EXPECT_GT(ita_of(light), 28.0);
  EXPECT_LT(ita_of(dark), -30.0);
}

TEST(Colour, ItaOfMapRejectsBadInputs) {
  const Tensor C = Tensor::full({3, 2, 2}, 0.5);
  test::expect_error([&] { ita_of_map(Tensor::full({2, 2, 2}, 0.5)); }, {"[3, H, W]", "float32[2,2,2]"});
  test::expect_error([&] { ita_of_map(C, Tensor::zeros({2, 2}, DType::u8)); }, {"selects no texel"});
  test::expect_error([&] { ita_of_map(C, Tensor::zeros({3, 2}, DType::u8)); }, {"mask", "uint8[2,2]"});
}

TEST(Colour, HsvKnownValuesAndRoundTrip) {
  const Hsv red = rgb_to_hsv({1.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(red[0], 0.0);
  EXPECT_DOUBLE_EQ(red[1], 1.0);
  EXPECT_DOUBLE_EQ(red[2], 1.0);
  EXPECT_NEAR(rgb_to_hsv({0.0, 1.0, 0.0})[0], 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(rgb_to_hsv({0.0, 0.0, 1.0})[0], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(rgb_to_hsv({1.0, 0.0, 0.5})[0], 11.0 / 12.0, 1e-12);
  const Hsv grey = rgb_to_hsv({0.4, 0.4, 0.4});
  EXPECT_EQ(grey[0], 0.0);
  EXPECT_EQ(grey[1], 0.0);
  EXPECT_DOUBLE_EQ(grey[2], 0.4);
  for (const Rgb& rgb : {Rgb{0.8, 0.4, 0.3}, Rgb{0.1, 0.7, 0.2}, Rgb{0.3, 0.2, 0.9}, Rgb{0.9, 0.1, 0.6}}) {
    const Rgb back = hsv_to_rgb(rgb_to_hsv(rgb));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], rgb[k], 1e-12);
  }
  // Hue wraps.
  const Rgb wrapped = hsv_to_rgb({1.25, 1.0, 1.0}), plain = hsv_to_rgb({0.25, 1.0, 1.0});
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(wrapped[k], plain[k], 1e-12);
  EXPECT_NEAR(hue_distance(0.95, 0.05), 0.1, 1e-12);
  EXPECT_NEAR(hue_distance(0.2, 0.7), 0.5, 1e-12);
  EXPECT_NEAR(hue_distance(0.3, 0.3), 0.0, 1e-12);
}

TEST(Colour, HsvMapsMatchScalarVersion) {
  const Tensor rgb = Tensor::from_vector(std::vector<float>{0.8f, 0.1f, 0.2f, 0.4f, 0.6f, 0.3f}, {3, 1, 2});
  const auto hsv = rgb_to_hsv_map(rgb).to_vector<float>();
  const Hsv first = rgb_to_hsv({0.8f, 0.2f, 0.6f});
  EXPECT_NEAR(hsv[0], first[0], 1e-6);
  EXPECT_NEAR(hsv[2], first[1], 1e-6);
  EXPECT_NEAR(hsv[4], first[2], 1e-6);
  const auto back = hsv_to_rgb_map(rgb_to_hsv_map(rgb)).to_vector<float>();
  const auto want = rgb.to_vector<float>();
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(back[i], want[i], 1e-6);
}

}  // namespace
}  // namespace hf::data
