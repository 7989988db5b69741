// Tsumura's ICA (spec §1.4): recovery of known melanin / hemoglobin maps made through the Beer-Lambert density
// model and through the biophysical skin model, with random shading; intensity invariance; determinism.
#include "datasets/prepare/tsumura_ica.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/rng.h"
#include "tests/support/op_check.h"

namespace hf::data {
namespace {

constexpr int64_t kSize = 64;
constexpr int64_t kTexels = kSize * kSize;

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= double(a.size());
  mb /= double(b.size());
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

std::vector<double> channel(const Tensor& map, int64_t c) {
  const auto v = map.to_double_vector();
  const int64_t n = map.size(1) * map.size(2);
  return std::vector<double>(v.begin() + c * n, v.begin() + (c + 1) * n);
}

// Spatially independent pigment maps: melanin uniform (sub-Gaussian), hemoglobin sparse blotches (super-Gaussian),
// and a shading field (a smooth ramp plus per-texel jitter) that darkens all channels alike.
struct Truth {
  std::vector<double> melanin, hemoglobin, shading;
};
Truth make_truth(uint64_t seed) {
  Generator gen(seed, 9);
  Truth t;
  for (int64_t i = 0; i < kTexels; ++i) {
    const int64_t x = i % kSize, y = i / kSize;
    t.melanin.push_back(gen.uniform());
    t.hemoglobin.push_back(-std::log(1.0 - gen.uniform()));  // exponential
    t.shading.push_back(0.25 * double(x) / kSize + 0.1 * std::sin(double(y) / 7.0) + 0.1 * gen.uniform());
  }
  return t;
}

struct BeerLambert {
  std::array<double, 3> sigma_m, sigma_h, bias;
};
BeerLambert beer_lambert() {
  // Effective RGB absorbances: melanin falls from blue to red, hemoglobin peaks in green.
  auto unit = [](std::array<double, 3> v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (double& x : v) x /= n;
    return v;
  };
  return {unit({0.25, 0.45, 0.80}), unit({0.15, 0.80, 0.50}), {0.10, 0.15, 0.20}};
}

Tensor render_beer_lambert(const Truth& t, const BeerLambert& m, double melanin_scale = 0.6,
                           double blood_scale = 0.15) {
  std::vector<float> c(3 * kTexels);
  for (int64_t i = 0; i < kTexels; ++i)
    for (int k = 0; k < 3; ++k)
      c[k * kTexels + i] = float(std::exp(-(melanin_scale * t.melanin[i] * m.sigma_m[k] +
                                            blood_scale * t.hemoglobin[i] * m.sigma_h[k] + m.bias[k] + t.shading[i])));
  return Tensor::from_vector(c, {3, kSize, kSize});
}

TEST(TsumuraIca, RecoversBeerLambertPigmentsUnderShading) {
  const Truth truth = make_truth(1);
  const BeerLambert bl = beer_lambert();
  const Tensor C = render_beer_lambert(truth, bl);
  const TsumuraIca model = fit_tsumura_ica({C}, {}, 42);
  const Tensor M = melanin_hemoglobin_map(model, C);
  ASSERT_EQ(M.describe(), "float32[3,64,64]");
  EXPECT_GT(correlation(channel(M, 0), truth.melanin), 0.95);
  EXPECT_GT(correlation(channel(M, 1), truth.hemoglobin), 0.95);
  // The raw densities are the truth up to scale and offset (no clamping in between).
  const Tensor D = pigment_density_maps(model, C);
  EXPECT_GT(correlation(channel(D, 0), truth.melanin), 0.999);
  EXPECT_GT(correlation(channel(D, 1), truth.hemoglobin), 0.999);
  // The density vectors point where the truth does (their (1,1,1) part comes from the regression on mean density).
  double cos_m = 0, cos_h = 0;
  for (int k = 0; k < 3; ++k) {
    cos_m += model.melanin_density[k] * bl.sigma_m[k];
    cos_h += model.hemoglobin_density[k] * bl.sigma_h[k];
  }
  EXPECT_GT(cos_m, 0.99);
  EXPECT_GT(cos_h, 0.99);
  for (float v : channel(M, 2)) EXPECT_FLOAT_EQ(v, float(kDefaultEumelaninShare));
}

// C_m, C_h -> the two-layer Kubelka-Munk model -> linear RGB, then shading. The pigments mix nonlinearly here
// (melanin screens the blood), so the linear density model holds only approximately; in lightly pigmented skin
// (OMLC: C_m 1.3-6.3 %), the regime Tsumura worked in, ICA still recovers the fractions (correlation > 0.95).
// Over darker, wider ranges it degrades; the second case prints that figure (docs/datasets.md).
struct KmCorrelation {
  double melanin, blood;
};
KmCorrelation skin_model_recovery(double melanin_min, double melanin_span, double blood_min, double blood_span) {
  const Truth truth = make_truth(2);
  const SkinLut lut(SkinModel(), {32, 2, 16, 2});
  std::vector<float> mel(kTexels), blood(kTexels);
  for (int64_t i = 0; i < kTexels; ++i) {
    const double sparse = std::pow(1.0 - std::exp(-truth.hemoglobin[i]), 3.0);  // uniform cubed: blotchy
    mel[i] = float(melanin_min + melanin_span * truth.melanin[i]);
    blood[i] = float(blood_min + blood_span * sparse);
  }
  const Tensor srgb = lut.render_srgb(Tensor::from_vector(mel, {kSize, kSize}), Tensor(),
                                      Tensor::from_vector(blood, {kSize, kSize}), 0.75);
  auto c = srgb.to_vector<float>();
  for (int64_t i = 0; i < kTexels; ++i)
    for (int k = 0; k < 3; ++k)
      c[k * kTexels + i] = float(srgb_decode(c[k * kTexels + i]) * std::exp(-truth.shading[i]));
  const Tensor C = Tensor::from_vector(c, {3, kSize, kSize});
  const TsumuraIca model = fit_tsumura_ica({C}, {}, 5);
  const Tensor D = pigment_density_maps(model, C);
  const KmCorrelation r{correlation(channel(D, 0), std::vector<double>(mel.begin(), mel.end())),
                        correlation(channel(D, 1), std::vector<double>(blood.begin(), blood.end()))};
  std::printf("  C_m %.0f-%.0f %%, C_h %.1f-%.1f %%: correlation melanin %.4f, hemoglobin %.4f\n", 100 * melanin_min,
              100 * (melanin_min + melanin_span), 100 * blood_min, 100 * (blood_min + blood_span), r.melanin, r.blood);
  return r;
}

TEST(TsumuraIca, RecoversSkinModelChromophoresUnderShading) {
  const KmCorrelation light = skin_model_recovery(0.01, 0.05, 0.005, 0.03);
  EXPECT_GT(light.melanin, 0.95);
  EXPECT_GT(light.blood, 0.95);
  const KmCorrelation darker = skin_model_recovery(0.05, 0.15, 0.01, 0.04);
  EXPECT_LT(darker.melanin, light.melanin);  // the documented degradation is real
  EXPECT_GT(darker.melanin, 0.7);
  EXPECT_GT(darker.blood, 0.7);
}

TEST(TsumuraIca, InvariantToGlobalIntensityScale) {
  const Truth truth = make_truth(3);
  const Tensor C = render_beer_lambert(truth, beer_lambert());
  Tensor dim = C.contiguous_copy();
  dim.mul_(0.6);
  const TsumuraIca a = fit_tsumura_ica({C}, {}, 7), b = fit_tsumura_ica({dim}, {}, 7);
  const auto ma = melanin_hemoglobin_map(a, C).to_vector<float>();
  const auto mb = melanin_hemoglobin_map(b, dim).to_vector<float>();
  const auto mab = melanin_hemoglobin_map(a, dim).to_vector<float>();
  double worst = 0, worst_cross = 0;
  for (size_t i = 0; i < ma.size(); ++i) {
    worst = std::max(worst, double(std::abs(ma[i] - mb[i])));
    worst_cross = std::max(worst_cross, double(std::abs(ma[i] - mab[i])));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_LT(worst_cross, 1e-4);
}

TEST(TsumuraIca, MasksSelectTheFittedPixels) {
  const Truth truth = make_truth(4);
  const Tensor C = render_beer_lambert(truth, beer_lambert());
  // Outside a centre square, overwrite with saturated blue that no pigment mixture makes.
  Tensor polluted = C.contiguous_copy();
  std::vector<uint8_t> mask(kTexels, 0);
  float* p = polluted.data<float>();
  for (int64_t i = 0; i < kTexels; ++i) {
    const int64_t x = i % kSize, y = i / kSize;
    const bool inside = x >= 8 && x < 56 && y >= 8 && y < 56;
    mask[i] = inside;
    if (!inside) p[i] = 0.02f, p[kTexels + i] = 0.05f, p[2 * kTexels + i] = 0.9f;
  }
  const TsumuraIca clean = fit_tsumura_ica({C}, {Tensor::from_vector(mask, {kSize, kSize})}, 1);
  const TsumuraIca masked = fit_tsumura_ica({polluted}, {Tensor::from_vector(mask, {kSize, kSize})}, 1);
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(clean.melanin_density[k], masked.melanin_density[k]);
    EXPECT_DOUBLE_EQ(clean.hemoglobin_density[k], masked.hemoglobin_density[k]);
  }
  EXPECT_EQ(masked.pixels, 48 * 48);
}

TEST(TsumuraIca, DeterministicForASeedAndStableAcrossSeeds) {
  const Truth truth = make_truth(5);
  const Tensor C = render_beer_lambert(truth, beer_lambert());
  const TsumuraIca a = fit_tsumura_ica({C}, {}, 11), b = fit_tsumura_ica({C}, {}, 11), c = fit_tsumura_ica({C}, {}, 12);
  EXPECT_EQ(a.melanin_density, b.melanin_density);
  EXPECT_EQ(a.hemoglobin_density, b.hemoglobin_density);
  EXPECT_EQ(a.bias, b.bias);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(a.melanin_density[k], c.melanin_density[k], 1e-4);
    EXPECT_NEAR(a.hemoglobin_density[k], c.hemoglobin_density[k], 1e-4);
  }
  test::expect_same_for_1_and_4_threads([&] { return melanin_hemoglobin_map(a, C).to_vector<float>(); });
}

TEST(TsumuraIca, RescaleMelaninScalesOnlyMelanin) {
  const Truth truth = make_truth(6);
  const Tensor C = render_beer_lambert(truth, beer_lambert());
  const TsumuraIca model = fit_tsumura_ica({C}, {}, 3);
  const auto same = rescale_melanin(model, C, 1.0).to_vector<float>(), orig = C.to_vector<float>();
  for (size_t i = 0; i < orig.size(); ++i) EXPECT_FLOAT_EQ(same[i], orig[i]);
  const Tensor D = pigment_density_maps(model, C), D2 = pigment_density_maps(model, rescale_melanin(model, C, 2.0));
  const auto m1 = channel(D, 0), m2 = channel(D2, 0), h1 = channel(D, 1), h2 = channel(D2, 1);
  for (size_t i = 0; i < m1.size(); i += 97) {
    EXPECT_NEAR(m2[i], 2.0 * m1[i], 1e-4);
    EXPECT_NEAR(h2[i], h1[i], 1e-4);
  }
}

TEST(TsumuraIca, RejectsBadInputs) {
  const Tensor C = render_beer_lambert(make_truth(7), beer_lambert());
  test::expect_error([&] { fit_tsumura_ica({}, {}, 0); }, {"no reflectance maps"});
  test::expect_error([&] { fit_tsumura_ica({C, C}, {Tensor::ones({kSize, kSize}, DType::u8)}, 0); },
                     {"1 masks for 2 maps"});
  test::expect_error([&] { fit_tsumura_ica({C}, {Tensor::zeros({kSize, kSize}, DType::u8)}, 0); },
                     {"select 0 pixels"});
  test::expect_error([&] { fit_tsumura_ica({C}, {Tensor::ones({kSize, 3}, DType::u8)}, 0); },
                     {"map 0", "mask", "uint8[64,64]"});
  test::expect_error([&] { fit_tsumura_ica({Tensor::full({3, 8, 8}, 0.4)}, {}, 0); }, {"fewer than two colour"});
  test::expect_error([&] { fit_tsumura_ica({Tensor::full({4, 8, 8}, 0.4)}, {}, 0); }, {"map 0", "[3, H, W]"});
  Tensor bad = C.contiguous_copy();
  bad.data<float>()[kTexels + 5] = NAN;
  test::expect_error([&] { fit_tsumura_ica({bad}, {}, 0); }, {"non-finite", "channel 1", "(0,5)"});
}

}  // namespace
}  // namespace hf::data
