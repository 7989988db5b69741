// Table 3's lip-hue protocol against the HSV baseline (spec §9.3).
#include "eval/lip_hue.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "datasets/dataset/map_data.h"
#include "eval/hsv_baseline.h"
#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/core/rng.h"
#include "framework/ops/ops.h"
#include "models/stylegan2/texture_maps.h"

namespace hf::eval {

namespace {

// Hue [R*R] of an sRGB map [3, R, R].
std::vector<double> hue_of(const Tensor& C) {
  const Tensor hsv = data::rgb_to_hsv_map(to_dtype(C, DType::f32).contiguous_copy());
  const std::vector<float> v = hsv.contiguous_copy().to_vector<float>();
  return std::vector<double>(v.begin(), v.begin() + C.size(1) * C.size(2));
}

void summarise(LipHueSide& s) {
  const double n = static_cast<double>(s.errors.size());
  s.mean = std::accumulate(s.errors.begin(), s.errors.end(), 0.0) / n;
  double var = 0;
  for (double e : s.errors) var += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(var / n);
}

int64_t count_inside(const Tensor& mask) {
  const std::vector<uint8_t> m = mask.contiguous_copy().to_vector<uint8_t>();
  return std::count_if(m.begin(), m.end(), [](uint8_t x) { return x != 0; });
}

}  // namespace

double lip_hue_error(const Tensor& a, const Tensor& b, const Tensor& mask) {
  HF_CHECK(a.dim() == 3 && a.size(0) == 3 && a.shape() == b.shape(), "lip_hue_error: the maps ", a.describe(), " and ",
           b.describe(), " should both be [3, R, R]");
  HF_CHECK(mask.dim() == 2 && mask.size(0) == a.size(1) && mask.size(1) == a.size(2), "lip_hue_error: the mask ",
           mask.describe(), " does not match the maps ", a.describe());
  const std::vector<double> ha = hue_of(a), hb = hue_of(b);
  const std::vector<uint8_t> m = to_dtype(mask, DType::u8).contiguous_copy().to_vector<uint8_t>();
  double sum = 0;
  int64_t n = 0;
  for (size_t i = 0; i < m.size(); ++i)
    if (m[i] != 0) {
      sum += data::hue_distance(ha[i], hb[i]);
      ++n;
    }
  HF_CHECK(n > 0, "lip_hue_error: the mask selects no texel");
  return sum / static_cast<double>(n);
}

std::vector<int64_t> nearest_by_ita(double ita, const std::vector<double>& candidates, int64_t k) {
  std::vector<int64_t> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int64_t x, int64_t y) {
    return std::abs(candidates[static_cast<size_t>(x)] - ita) < std::abs(candidates[static_cast<size_t>(y)] - ita);
  });
  order.resize(static_cast<size_t>(std::min<int64_t>(k, static_cast<int64_t>(order.size()))));
  return order;
}

LipHueResult run_lip_hue(const pipeline::HeadPipeline& pipe, const std::filesystem::path& file,
                         const LipHueOptions& o) {
  HF_CHECK(o.heads >= 1, "--heads ", o.heads, ": expected at least 1");
  HF_CHECK(o.alpha_src > 0 && o.alpha_tgt > 0, "--alphas ", o.alpha_src, ",", o.alpha_tgt,
           ": expected two skin-tone scalars > 0");
  NoGradGuard ng;
  const mesh_vae::GeometryGenerator& F = pipe.geometry();
  stylegan2::LoadedTexture& G = pipe.texture();
  const mesh_vae::SamplingDistribution dist = F.class_sampler().resolve({});
  LipHueResult out;
  data::MapData maps;
  std::vector<Tensor> train_C;
  std::vector<double> train_ita;
  Tensor skin, lips;
  double residual = 0, moved = 0;
  for (int64_t i = 0; i < o.heads; ++i) {
    Generator gen(o.seed, static_cast<uint64_t>(i));
    const std::vector<float> z_g = mesh_vae::sample_latent(dist, 1.0, gen);
    const std::vector<float> z_t = stylegan2::draw_texture_latent(G.options.z_dim, gen);
    const stylegan2::TextureMaps tm = stylegan2::generate_texture_maps(
        *G.G, Tensor::from_vector<float>(z_t, {1, G.options.z_dim}),
        Tensor::from_vector<float>(z_g, {1, F.latent_dim()}), 1.0);
    const Tensor M = contiguous(select(tm.melanin_map, 0, 0)), H = contiguous(select(tm.detail_map, 0, 0));
    // In [0, 1] as a head folder stores C: HSV (and the fit's start) sees the same colours as the comparison.
    const Tensor C_src = clamp(pipe.reflectance_map(pipe.color_map(M, o.alpha_src), H), 0.0, 1.0).contiguous_copy();
    const Tensor C_tgt = clamp(pipe.reflectance_map(pipe.color_map(M, o.alpha_tgt), H), 0.0, 1.0).contiguous_copy();
    if (i == 0) {  // the dataset at C's resolution
      out.res = C_src.size(1);
      maps = data::read_map_data(file, out.res, {"C"});
      out.synthetic = maps.synthetic;
      for (const char* m : {"skin", "lips"})
        HF_CHECK(maps.masks.count(m) && count_inside(maps.masks.at(m)) > 0, file.string(), ": /masks/", out.res, "/",
                 m, " is missing or empty; the lip-hue protocol needs it");
      skin = maps.masks.at("skin");
      lips = maps.masks.at("lips");
      out.skin_texels = count_inside(skin);
      out.lip_texels = count_inside(lips);
      for (int64_t s : maps.indices(0)) {
        train_C.push_back(contiguous(select(maps.map("C"), 0, s)));
        train_ita.push_back(data::ita_of_map(train_C.back(), skin));
      }
      HF_CHECK(!train_C.empty(), file.string(), " has no training subjects (every /split entry is 1)");
      out.training_subjects = static_cast<int64_t>(train_C.size());
    }
    const data::Lab target = data::mean_lab_of_map(C_tgt, skin);
    const HsvFit fit = fit_hsv_offset(C_src, skin, target);
    moved += fit.start_residual_lab;  // measured as the fit measures its residual
    residual += fit.residual_lab;
    const Tensor C_hsv = apply_hsv_offset(C_src, fit.offset);
    auto compare = [&](const Tensor& C, LipHueSide& side) {
      for (int64_t j : nearest_by_ita(data::ita_of_map(C, skin), train_ita, kLipHueNeighbours))
        side.errors.push_back(lip_hue_error(C, train_C[static_cast<size_t>(j)], lips));
    };
    compare(C_tgt, out.ours);
    compare(C_hsv, out.hsv);
  }
  summarise(out.ours);
  summarise(out.hsv);
  out.mean_fit_residual_lab = residual / static_cast<double>(o.heads);
  out.mean_source_target_lab = moved / static_cast<double>(o.heads);
  return out;
}

}  // namespace hf::eval
