// The translators' figures (issue 12): G_A's dE2000 per alpha, G_C's response to an edit of H.
#include "eval/translator_figures.h"

#include <functional>

#include <algorithm>
#include <cmath>

#include "eval/delta_e2000.h"
#include "framework/core/error.h"
#include "framework/ops/concat.h"
#include "framework/ops/shape.h"

namespace hf::eval {

namespace {

double clamp01(double v) { return std::min(1.0, std::max(0.0, v)); }

// Per-texel dE2000 of two sRGB-encoded [3, R, R] maps at the texels of `mask` ([R, R] u8; undefined: all).
std::vector<double> texel_de(const Tensor& x, const Tensor& y, const Tensor& mask) {
  const std::vector<float> a = x.contiguous_copy().to_vector<float>(), b = y.contiguous_copy().to_vector<float>();
  const int64_t n = x.size(1) * x.size(2);
  const std::vector<uint8_t> m = mask.defined() ? mask.to_vector<uint8_t>() : std::vector<uint8_t>(n, 1);
  std::vector<double> out(static_cast<size_t>(n), -1.0);
  for (int64_t i = 0; i < n; ++i) {
    if (!m[static_cast<size_t>(i)]) continue;
    const data::Lab la = data::srgb_to_lab({clamp01(a[i]), clamp01(a[n + i]), clamp01(a[2 * n + i])});
    const data::Lab lb = data::srgb_to_lab({clamp01(b[i]), clamp01(b[n + i]), clamp01(b[2 * n + i])});
    out[static_cast<size_t>(i)] = delta_e2000(la, lb);
  }
  return out;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// The q-quantile by linear interpolation between order statistics (as data::percentile).
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Tensor skin_of(const data::MapData& d) {
  auto it = d.masks.find("skin");
  return it == d.masks.end() ? Tensor() : it->second;
}

}  // namespace

SkinToneError skin_tone_error(const pix2pix::TranslatorModel& ga, const data::MapData& d,
                              const std::vector<int64_t>& subjects, const std::vector<double>& held_out) {
  HF_CHECK(ga.task().stage == "skin_tone", "skin-tone error: the model is a '", ga.task().stage,
           "' translator, expected skin_tone (G_A)");
  HF_CHECK(!d.alphas.empty(), "skin-tone error: ", d.file.string(), " has no /alphas (no C_alpha family)");
  const Tensor& M = d.map("M");
  const Tensor& Aa = d.map("A_alpha");
  const Tensor skin = skin_of(d);
  const int64_t R = d.res;
  int64_t k1 = -1;  // the subject's own tone, alpha = 1
  for (size_t k = 0; k < d.alphas.size(); ++k)
    if (std::abs(d.alphas[k] - 1.0) < 1e-9) k1 = static_cast<int64_t>(k);
  SkinToneError out;
  out.subjects = static_cast<int64_t>(subjects.size());
  for (size_t k = 0; k < d.alphas.size(); ++k) {
    SkinToneError::PerAlpha pa;
    pa.alpha = d.alphas[k];
    pa.trained = std::none_of(held_out.begin(), held_out.end(), [&](double h) { return std::abs(h - pa.alpha) < 1e-9; });
    std::vector<double> all, change;
    for (int64_t s : subjects) {
      const Tensor x = concat({slice(M, 0, s, s + 1), Tensor::full({1, 1, R, R}, pa.alpha)}, 1);  // raw alpha
      const Tensor pred = select(ga.translate(x), 0, 0);
      const Tensor truth = select(select(Aa, 0, s), 0, static_cast<int64_t>(k));
      for (double v : texel_de(pred, truth, skin))
        if (v >= 0) all.push_back(v);
      if (k1 >= 0)
        for (double v : texel_de(select(select(Aa, 0, s), 0, k1), truth, skin))
          if (v >= 0) change.push_back(v);
    }
    HF_CHECK(!all.empty(), "skin-tone error: no texels to compare");
    out.texels = static_cast<int64_t>(all.size()) / std::max<int64_t>(out.subjects, 1);
    pa.mean_de = mean_of(all);
    pa.p95_de = quantile(all, 0.95);
    if (k1 >= 0) pa.change_de = mean_of(change);
    out.alphas.push_back(pa);
  }
  return out;
}

ToneSweep tone_sweep(const pix2pix::TranslatorModel& ga, const data::MapData& d, const std::vector<int64_t>& subjects,
                     int64_t steps) {
  HF_CHECK(ga.task().stage == "skin_tone", "tone sweep: the model is a '", ga.task().stage,
           "' translator, expected skin_tone (G_A)");
  HF_CHECK(!d.alphas.empty(), "tone sweep: ", d.file.string(), " has no /alphas (no C_alpha family)");
  HF_CHECK(steps >= 1, "tone sweep: steps must be at least 1, got ", steps);
  HF_CHECK(!subjects.empty(), "tone sweep: no subjects");
  const Tensor& M = d.map("M");
  const Tensor& Aa = d.map("A_alpha");
  const Tensor skin = skin_of(d);
  const int64_t R = d.res;
  const double lo = *std::min_element(d.alphas.begin(), d.alphas.end());
  const double hi = *std::max_element(d.alphas.begin(), d.alphas.end());
  auto mean_lightness = [&](const std::function<Tensor(int64_t)>& map_of) {
    double sum = 0;
    for (int64_t s : subjects) sum += data::mean_lab_of_map(map_of(s), skin)[0];
    return sum / static_cast<double>(subjects.size());
  };
  ToneSweep out;
  for (int64_t i = 0; i <= steps; ++i) {
    const double alpha = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(steps);
    out.points.push_back({alpha, mean_lightness([&](int64_t s) {
                            const Tensor x = concat({slice(M, 0, s, s + 1), Tensor::full({1, 1, R, R}, alpha)}, 1);
                            return select(ga.translate(x), 0, 0);
                          })});
  }
  for (size_t k = 0; k < d.alphas.size(); ++k)
    out.truth.push_back({d.alphas[k], mean_lightness([&](int64_t s) {
                           return select(select(Aa, 0, s), 0, static_cast<int64_t>(k));
                         })});
  const double overall = out.points.back().lightness - out.points.front().lightness;
  out.smallest_step = 1e300;
  for (size_t i = 1; i < out.points.size(); ++i) {
    const double step = out.points[i].lightness - out.points[i - 1].lightness;
    if (step * overall < 0) ++out.reversals;
    out.largest_step = std::max(out.largest_step, std::abs(step));
    out.smallest_step = std::min(out.smallest_step, std::abs(step));
  }
  out.monotone = out.reversals == 0;
  return out;
}

EditEffect edit_effect(const pix2pix::TranslatorModel& gc, const Tensor& A, const Tensor& H, const Tensor& H_edit,
                       const Tensor& skin_mask, int64_t margin) {
  HF_CHECK(gc.task().stage == "reflectance", "edit effect: the model is a '", gc.task().stage,
           "' translator, expected reflectance (G_C)");
  HF_CHECK(H.shape() == H_edit.shape() && H.dim() == 3 && H.size(0) == 1, "edit effect: H ", H.describe(),
           " and the edited H ", H_edit.describe(), " should both be [1, R, R]");
  const int64_t R = H.size(1), W = H.size(2);
  const Tensor before = select(gc.translate(unsqueeze(concat({A, H}, 0), 0)), 0, 0);
  const Tensor after = select(gc.translate(unsqueeze(concat({A, H_edit}, 0), 0)), 0, 0);
  const std::vector<double> de = texel_de(before, after, skin_mask);
  const std::vector<float> h0 = H.contiguous_copy().to_vector<float>(), h1 = H_edit.contiguous_copy().to_vector<float>();
  std::vector<uint8_t> near(static_cast<size_t>(R * W), 0);
  for (int64_t r = 0; r < R; ++r)
    for (int64_t c = 0; c < W; ++c) {
      if (std::abs(h0[static_cast<size_t>(r * W + c)] - h1[static_cast<size_t>(r * W + c)]) <= 1e-6) continue;
      for (int64_t i = std::max<int64_t>(0, r - margin); i <= std::min(R - 1, r + margin); ++i)
        for (int64_t j = std::max<int64_t>(0, c - margin); j <= std::min(W - 1, c + margin); ++j)
          near[static_cast<size_t>(i * W + j)] = 1;
    }
  std::vector<double> in, out;
  for (size_t i = 0; i < de.size(); ++i)
    if (de[i] >= 0) (near[i] ? in : out).push_back(de[i]);
  HF_CHECK(!in.empty(), "edit effect: the edit changes no skin texel of H");
  EditEffect e;
  e.inside = static_cast<int64_t>(in.size());
  e.outside = static_cast<int64_t>(out.size());
  e.inside_mean = mean_of(in);
  e.inside_max = in.empty() ? 0.0 : *std::max_element(in.begin(), in.end());
  e.outside_mean = mean_of(out);
  e.outside_p99 = quantile(out, 0.99);
  e.outside_max = out.empty() ? 0.0 : *std::max_element(out.begin(), out.end());
  int64_t below = 0;
  for (double v : out) below += v < 1.0;
  e.outside_below_1 = out.empty() ? 1.0 : static_cast<double>(below) / static_cast<double>(out.size());
  return e;
}

Tensor edited_high_frequency(const Tensor& H, const data::MapData& d, const std::string& erase, int64_t wrinkles) {
  Tensor out = H.contiguous_copy();
  float* h = out.data<float>();
  const int64_t R = out.size(1), W = out.size(2);
  if (!erase.empty()) {
    auto it = d.masks.find(erase);
    HF_CHECK(it != d.masks.end(), d.file.string(), ": no mask '/masks/", d.res, "/", erase, "' to erase");
    const std::vector<uint8_t> m = it->second.to_vector<uint8_t>();
    for (int64_t i = 0; i < R * W; ++i)
      if (m[static_cast<size_t>(i)]) h[i] = 0.0f;
  }
  if (wrinkles > 0) {
    auto it = d.masks.find("brows");
    HF_CHECK(it != d.masks.end(), d.file.string(), ": no mask '/masks/", d.res, "/brows' to draw wrinkles above");
    const std::vector<uint8_t> m = it->second.to_vector<uint8_t>();
    int64_t top = R, c0 = W, c1 = -1;
    for (int64_t r = 0; r < R; ++r)
      for (int64_t c = 0; c < W; ++c)
        if (m[static_cast<size_t>(r * W + c)]) top = std::min(top, r), c0 = std::min(c0, c), c1 = std::max(c1, c);
    HF_CHECK(c1 >= 0, d.file.string(), ": the brows mask is empty");
    for (int64_t k = 1; k <= wrinkles; ++k) {
      const int64_t r = top - 2 * k;  // rows above the brows (row 0 is the top of the map)
      if (r < 0) break;
      for (int64_t c = c0; c <= c1; ++c) h[r * W + c] = 1.0f;
    }
  }
  return out;
}

}  // namespace hf::eval
