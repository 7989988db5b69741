// The per-texel inverse of the skin model: known (C_m, C_h) rendered and darkened by shading are recovered.
#include "datasets/prepare/chromophore_fit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/error.h"
#include "tests/support/op_check.h"

namespace hf::data {
namespace {

const SkinLut& lut() {
  static const SkinLut table;
  return table;
}

Rgb shaded(const Rgb& rgb, double factor) { return {rgb[0] * factor, rgb[1] * factor, rgb[2] * factor}; }

TEST(ChromophoreFit, RecoversMelaninAndBloodOfAnAlbedo) {
  for (double melanin : {0.02, 0.06, 0.12, 0.25, 0.4})
    for (double blood : {0.005, 0.02, 0.06}) {
      const ChromophoreFit fit = fit_chromophores(lut(), lut().linear_rgb({melanin, kDefaultEumelaninShare, blood, 0.75}));
      EXPECT_NEAR(fit.melanin, melanin, 0.02 * melanin + 1e-3) << melanin << " " << blood;
      // Under a dark epidermis the dermis hardly shows, so blood is only checked in lighter skin.
      if (melanin <= 0.12) {
        EXPECT_NEAR(fit.blood, blood, 0.1 * blood + 1e-3) << melanin << " " << blood;
      }
      EXPECT_EQ(fit.shading, 0.0);
      EXPECT_LT(fit.residual, 1e-3);
    }
}

// With a free darkening, melanin is identifiable only where its chromaticity differs from a darkened lighter skin:
// in light skin it is, in dark skin a lighter skin in shadow fits as well (so fit_shading is off by default).
TEST(ChromophoreFit, SeparatesShadingFromMelaninInLightSkin) {
  ChromophoreFitOptions o;
  o.fit_shading = true;
  for (double melanin : {0.02, 0.05})
    for (double blood : {0.01, 0.03}) {
      const Rgb rgb = shaded(lut().linear_rgb({melanin, kDefaultEumelaninShare, blood, 0.75}), 0.7);
      const ChromophoreFit fit = fit_chromophores(lut(), rgb, o);
      EXPECT_NEAR(fit.melanin, melanin, 0.05 * melanin + 1e-3) << melanin << " " << blood;
      EXPECT_NEAR(fit.blood, blood, 0.1 * blood + 1e-3) << melanin << " " << blood;
      EXPECT_NEAR(fit.shading, -std::log(0.7), 0.02) << melanin << " " << blood;
    }
}

TEST(ChromophoreFit, MapMatchesPointFitsAndRejectsBadInput) {
  const Rgb a = lut().linear_rgb({0.05, 0.7, 0.03, 0.75}), b = lut().linear_rgb({0.2, 0.7, 0.01, 0.75});
  const Tensor C = Tensor::from_vector(std::vector<float>{float(a[0]), float(b[0]), float(a[1]), float(b[1]),
                                                          float(a[2]), float(b[2])},
                                       {3, 1, 2});
  const auto m = fit_chromophore_map(lut(), C).to_vector<float>();
  const ChromophoreFit fa = fit_chromophores(lut(), {float(a[0]), float(a[1]), float(a[2])});
  EXPECT_NEAR(m[0], fa.melanin / kMelaninMax, 1e-6);
  EXPECT_NEAR(m[2], fa.blood / kBloodMax, 1e-6);
  EXPECT_NEAR(m[4], kDefaultEumelaninShare, 1e-6);
  EXPECT_NEAR(m[1], 0.2 / kMelaninMax, 0.01);
  test::expect_error([&] { fit_chromophore_map(lut(), Tensor::zeros({2, 1, 2})); }, {"[3, H, W]"});
  test::expect_error([&] { fit_chromophores(lut(), {NAN, 0.2, 0.1}); }, {"non-finite"});
}

}  // namespace
}  // namespace hf::data
