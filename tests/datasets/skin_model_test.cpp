// The biophysical skin model (../shared/docs/skin-model.md): its calibration point, monotonicity, the embedded
// spectra against the published CSVs, the lookup table against the exact model, and map rendering.
#include "datasets/skin/skin_model.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "framework/core/error.h"
#include "framework/core/rng.h"
#include "framework/core/threads.h"
#include "tests/support/op_check.h"

namespace hf::data {
namespace {

Lab lab_of(const SkinModel& model, const Chromophores& c) { return linear_srgb_to_lab(model.linear_rgb(c)); }

// The calibration point of skin-model.md: ITA and L* for C_m = 1 ... 43 % with beta 0.7, C_h 2 %, gamma 0.75.
// The note rounds to whole degrees and gives L* "from 78 to 28"; 2 degrees and 1.5 L* leave room for that rounding
// and nothing more (the same model with another wavelength step or illuminant table moves ITA by several degrees).
TEST(SkinModel, CalibrationPointOfTheNote) {
  const SkinModel model;
  const double melanin[] = {0.01, 0.03, 0.06, 0.11, 0.16, 0.25, 0.35, 0.43};
  const double want_ita[] = {69, 51, 30, 4, -18, -45, -58, -64};
  std::printf("  C_m     L*      a*      b*      ITA    category\n");
  for (int i = 0; i < 8; ++i) {
    const Lab lab = lab_of(model, {melanin[i], 0.7, 0.02, 0.75});
    const double ita = ita_degrees(lab[0], lab[2]);
    std::printf("  %4.0f%%  %6.2f  %6.2f  %6.2f  %6.1f  %s\n", 100 * melanin[i], lab[0], lab[1], lab[2], ita,
                ita_category(ita).c_str());
    EXPECT_NEAR(ita, want_ita[i], 2.0) << "C_m = " << melanin[i];
    EXPECT_GE(lab[2], 10.0) << "b* of C_m = " << melanin[i];
    EXPECT_LE(lab[2], 22.0) << "b* of C_m = " << melanin[i];
  }
  EXPECT_NEAR(lab_of(model, {0.01, 0.7, 0.02, 0.75})[0], 78.0, 1.5);
  EXPECT_NEAR(lab_of(model, {0.43, 0.7, 0.02, 0.75})[0], 28.0, 1.5);
}

// The eight calibration points skip "tan" (10-28 degrees lies between C_m = 6 and 11 %), so the six categories
// are checked over the melanin range itself.
TEST(SkinModel, MelaninRangeCoversAllSixItaCategories) {
  const SkinModel model;
  std::set<ItaCategory> categories;
  for (int i = 1; i <= 43; ++i) {
    const Lab lab = lab_of(model, {0.01 * i, 0.7, 0.02, 0.75});
    categories.insert(ita_category_of(ita_degrees(lab[0], lab[2])));
  }
  EXPECT_EQ(categories.size(), size_t(kItaCategoryCount));
}

// More melanin is darker everywhere. More blood is redder (a* up) in light skin; in dark skin the epidermis
// screens the dermis, so blood moves a* far less (in this model a* even dips slightly above C_m ~ 0.1).
TEST(SkinModel, MoreMelaninIsDarkerAndMoreBloodIsRedder) {
  const SkinModel model;
  double last_L = 101.0;
  for (int i = 0; i <= 20; ++i) {
    const double L = lab_of(model, {0.05 * i, 0.7, 0.02, 0.75})[0];
    EXPECT_LT(L, last_L) << "C_m = " << 0.05 * i;
    last_L = L;
  }
  for (double melanin : {0.01, 0.02, 0.04}) {
    double last_a = -1e9;
    for (int i = 0; i <= 10; ++i) {
      const double a = lab_of(model, {melanin, 0.7, 0.01 * i, 0.75})[1];
      EXPECT_GT(a, last_a) << "C_m = " << melanin << ", C_h = " << 0.01 * i;
      last_a = a;
    }
  }
  const auto blood_shift = [&](double melanin) {
    return std::abs(lab_of(model, {melanin, 0.7, 0.06, 0.75})[1] - lab_of(model, {melanin, 0.7, 0.0, 0.75})[1]);
  };
  EXPECT_GT(blood_shift(0.02), 5.0 * blood_shift(0.3));
}

TEST(SkinModel, ReflectanceIsPhysical) {
  const SkinModel model;
  for (double melanin : {0.0, 0.1, 1.0})
    for (double blood : {0.0, 0.05, 1.0}) {
      const Spectrum r = model.reflectance_spectrum({melanin, 0.5, blood, 0.5});
      for (double v : r) {
        EXPECT_GT(v, 0.0);
        EXPECT_LT(v, 1.0);
      }
    }
  // Melanin absorbs blue more than red, so light skin reflects more at 700 than at 400 nm.
  const Spectrum r = model.reflectance_spectrum({0.05, 0.7, 0.02, 0.75});
  EXPECT_GT(r.back(), r.front());
  // Pheomelanin is yellower than eumelanin: more pheomelanin raises b*.
  EXPECT_GT(lab_of(model, {0.1, 0.0, 0.02, 0.75})[2], lab_of(model, {0.1, 1.0, 0.02, 0.75})[2]);
}

TEST(SkinModel, RejectsFractionsOutsideZeroOne) {
  const SkinModel model;
  test::expect_error([&] { model.srgb({1.2, 0.7, 0.02, 0.75}); }, {"melanin", "[0, 1]", "1.2"});
  test::expect_error([&] { model.srgb({0.1, 0.7, -0.1, 0.75}); }, {"blood", "-0.1"});
  test::expect_error([&] { model.srgb({0.1, 0.7, 0.02, NAN}); }, {"oxygenation"});
}

TEST(SkinModel, MChannelsNormaliseAndClamp) {
  const auto m = m_channels({0.25, 0.6, 0.05, 0.75});
  EXPECT_DOUBLE_EQ(m[0], 0.5);
  EXPECT_DOUBLE_EQ(m[1], 0.5);
  EXPECT_DOUBLE_EQ(m[2], 0.6);
  const auto high = m_channels({0.9, 0.7, 0.3, 0.75});
  EXPECT_EQ(high[0], 1.0);
  EXPECT_EQ(high[1], 1.0);
  const Chromophores back = chromophores_from_m(m);
  EXPECT_DOUBLE_EQ(back.melanin, 0.25);
  EXPECT_DOUBLE_EQ(back.blood, 0.05);
  EXPECT_DOUBLE_EQ(back.eumelanin_share, 0.6);
  const Tensor map = m_map(Tensor::full({2, 2}, 0.1), Tensor::full({2, 2}, 0.02));
  const auto v = map.to_vector<float>();
  EXPECT_NEAR(v[0], 0.2, 1e-6);
  EXPECT_NEAR(v[4], 0.2, 1e-6);
  EXPECT_NEAR(v[8], kDefaultEumelaninShare, 1e-6);
}

// ---- embedded spectra against ../shared -------------------------------------------------------------------------
std::map<int, std::vector<double>> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::string line;
  std::getline(in, line);  // header
  std::map<int, std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> values;
    while (std::getline(ss, cell, ',')) values.push_back(std::stod(cell));
    if (!values.empty()) rows[int(std::lround(values[0]))] = std::vector<double>(values.begin() + 1, values.end());
  }
  return rows;
}

TEST(SkinSpectra, EmbeddedTablesAreThePublishedValues) {
  HF_REQUIRE_SHARED(shared);
  const auto dir = shared / "data" / "skin-spectra";
  const auto melanin = read_csv(dir / "melanin_extinction_biofacenet_10nm.csv");
  const auto hb = read_csv(dir / "hemoglobin_molar_extinction_prahl.csv");
  const auto cmf = read_csv(dir / "cie1931_2deg_xyz_cmf_1nm.csv");
  const auto d65 = read_csv(dir / "cie_illuminant_D65_5nm.csv");
  const auto a = read_csv(dir / "cie_illuminant_A_5nm.csv");
  for (size_t i = 0; i < spectra::kSpectrumSamples; ++i) {
    const int wl = int(spectra::wavelength_nm(i));
    ASSERT_TRUE(melanin.count(wl) && hb.count(wl) && cmf.count(wl) && d65.count(wl) && a.count(wl)) << wl;
    EXPECT_EQ(spectra::kEumelaninExtinction[i], melanin.at(wl)[0]) << wl;
    EXPECT_EQ(spectra::kPheomelaninExtinction[i], melanin.at(wl)[1]) << wl;
    EXPECT_EQ(spectra::kHbO2MolarExtinction[i], hb.at(wl)[0]) << wl;
    EXPECT_EQ(spectra::kHbMolarExtinction[i], hb.at(wl)[1]) << wl;
    EXPECT_EQ(spectra::kCieXBar[i], cmf.at(wl)[0]) << wl;
    EXPECT_EQ(spectra::kCieYBar[i], cmf.at(wl)[1]) << wl;
    EXPECT_EQ(spectra::kCieZBar[i], cmf.at(wl)[2]) << wl;
    EXPECT_EQ(spectra::kIlluminantD65[i], d65.at(wl)[0]) << wl;
    EXPECT_EQ(spectra::kIlluminantA[i], a.at(wl)[0]) << wl;
  }
}

TEST(SkinSpectra, KnownAnchorValues) {
  // Anchors quoted in ../shared/data/skin-spectra/PROVENANCE.md and the CIE tables (work without ../shared).
  EXPECT_EQ(spectra::kEumelaninExtinction.front(), 14.63662677);
  EXPECT_EQ(spectra::kPheomelaninExtinction.back(), 0.6126460177);
  EXPECT_EQ(spectra::kHbO2MolarExtinction.front(), 266232.0);
  EXPECT_EQ(spectra::kCieYBar[16], 0.995);  // 560 nm
  EXPECT_EQ(spectra::kIlluminantD65[16], 100.0);
  EXPECT_EQ(spectra::wavelength_nm(32), 720.0);
}

// ---- the lookup table --------------------------------------------------------------------------------------------
double max_abs_diff(const Rgb& a, const Rgb& b) {
  return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
}

TEST(SkinLut, WithinOneLevelOf255OfTheExactModel) {
  const SkinModel model;
  const SkinLut lut(model);
  Generator gen(7, 0);
  double worst = 0.0;
  for (int i = 0; i < 3000; ++i) {
    // Uniform in the LUT's grid coordinates (square root for melanin and blood), so every cell is probed.
    const double um = gen.uniform(), ub = gen.uniform();
    const Chromophores c{um * um, gen.uniform(), ub * ub * kBloodMax, gen.uniform()};
    worst = std::max(worst, max_abs_diff(lut.srgb(c), model.srgb(c)));
  }
  std::printf("  LUT %dx%dx%dx%d: worst sRGB error over 3000 random points %.5f (%.2f / 255)\n",
              lut.options().melanin_samples, lut.options().eumelanin_samples, lut.options().blood_samples,
              lut.options().oxygenation_samples, worst, worst * 255.0);
  EXPECT_LT(worst, 1.0 / 255.0);
  // At grid nodes the table is the model (up to float storage).
  EXPECT_LT(max_abs_diff(lut.srgb({0.0, 0.0, 0.0, 0.0}), model.srgb({0.0, 0.0, 0.0, 0.0})), 1e-6);
  EXPECT_LT(max_abs_diff(lut.srgb({1.0, 1.0, kBloodMax, 1.0}), model.srgb({1.0, 1.0, kBloodMax, 1.0})), 1e-6);
}

TEST(SkinLut, ClampsOutsideItsDomain) {
  const SkinLut lut;
  EXPECT_EQ(lut.srgb({1.7, 0.7, 0.02, 0.75}), lut.srgb({1.0, 0.7, 0.02, 0.75}));
  EXPECT_EQ(lut.srgb({0.1, 0.7, 0.5, 0.75}), lut.srgb({0.1, 0.7, kBloodMax, 0.75}));
  EXPECT_EQ(lut.srgb({-0.1, 0.7, 0.02, 0.75}), lut.srgb({0.0, 0.7, 0.02, 0.75}));
}

TEST(SkinLut, RenderMatchesPointLookupsAndIsThreadIndependent) {
  const SkinLut lut;
  const int64_t h = 16, w = 12;
  Generator gen(3, 1);
  std::vector<float> mel(h * w), eu(h * w), blood(h * w), oxy(h * w);
  for (int64_t i = 0; i < h * w; ++i) {
    mel[i] = float(0.4 * gen.uniform());
    eu[i] = float(gen.uniform());
    blood[i] = float(0.08 * gen.uniform());
    oxy[i] = float(0.6 + 0.3 * gen.uniform());
  }
  const Tensor M = Tensor::from_vector(mel, {h, w}), E = Tensor::from_vector(eu, {h, w}),
               B = Tensor::from_vector(blood, {h, w}), O = Tensor::from_vector(oxy, {h, w});
  const Tensor C = lut.render_srgb(M, E, B, O);
  ASSERT_EQ(C.describe(), "float32[3,16,12]");
  const auto c = C.to_vector<float>();
  for (int64_t i = 0; i < h * w; i += 7) {
    const Rgb want = lut.srgb({mel[i], eu[i], blood[i], oxy[i]});
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(c[k * h * w + i], float(want[k]));
  }
  // A scalar oxygenation and an undefined eumelanin map take the defaults.
  const auto d = lut.render_srgb(M, Tensor(), B, 0.75).to_vector<float>();
  const Rgb want0 = lut.srgb({mel[0], kDefaultEumelaninShare, blood[0], 0.75});
  EXPECT_FLOAT_EQ(d[0], float(want0[0]));
  test::expect_same_for_1_and_4_threads([&] { return lut.render_srgb(M, E, B, O).to_vector<float>(); });
}

// Prints the cost synth pays (informational; the assertion only guards against a pathological slowdown).
TEST(SkinLut, BuildAndRenderCost) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const SkinLut lut;
  const auto t1 = clock::now();
  const Tensor M = Tensor::full({128, 128}, 0.1), B = Tensor::full({128, 128}, 0.03);
  const int renders = 20;
  for (int i = 0; i < renders; ++i) lut.render_srgb(M, Tensor(), B, 0.75);
  const auto t2 = clock::now();
  const double build_s = std::chrono::duration<double>(t1 - t0).count();
  const double render_ms = 1e3 * std::chrono::duration<double>(t2 - t1).count() / renders;
  std::printf("  LUT build %.3f s, render of a 128x128 map %.2f ms (%d threads)\n", build_s, render_ms,
              num_threads());
  EXPECT_LT(render_ms, 1000.0);
}

TEST(SkinLut, RenderRejectsBadMaps) {
  const SkinLut lut(SkinModel(), {8, 2, 4, 2});
  const Tensor M = Tensor::full({4, 4}, 0.1), B = Tensor::full({4, 4}, 0.02);
  test::expect_error([&] { lut.render_srgb(M, Tensor(), Tensor::full({4, 3}, 0.02)); }, {"blood", "[4,4]", "[4,3]"});
  test::expect_error([&] { lut.render_srgb(Tensor::full({4}, 0.1), Tensor(), B); }, {"melanin", "[H, W]"});
  Tensor bad = Tensor::full({4, 4}, 0.1);
  bad.data<float>()[5] = NAN;
  test::expect_error([&] { lut.render_srgb(bad, Tensor(), B); }, {"non-finite melanin", "(1,1)"});
  test::expect_error([&] { SkinLut(SkinModel(), {1, 2, 4, 2}); }, {"SkinLutOptions"});
}

}  // namespace
}  // namespace hf::data
