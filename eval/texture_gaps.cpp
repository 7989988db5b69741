// The group and beard gaps of M (paper §3.2's claim that texture follows geometry; issue 11 "Figures").
#include "eval/texture_gaps.h"

#include <cmath>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/ops/ops.h"
#include "models/stylegan2/texture_maps.h"

namespace hf::eval {

namespace {

const Tensor& mask_of(const data::MapData& d, const std::string& name) {
  const auto it = d.masks.find(name);
  HF_CHECK(it != d.masks.end(), d.file.string(), ": no mask '/masks/", d.res, "/", name,
           "', which the texture gaps need");
  return it->second;
}

Gap gap_of(const std::vector<double>& a, const std::vector<double>& b) {
  auto stats = [](const std::vector<double>& v, double& m, double& var) {
    m = 0;
    for (double x : v) m += x / static_cast<double>(v.size());
    var = 0;
    for (double x : v) var += (x - m) * (x - m) / static_cast<double>(std::max<size_t>(v.size() - 1, 1));
  };
  Gap g;
  double va = 0, vb = 0;
  stats(a, g.a, va);
  stats(b, g.b, vb);
  g.n_a = static_cast<int64_t>(a.size());
  g.n_b = static_cast<int64_t>(b.size());
  g.gap = g.b - g.a;
  g.se = std::sqrt(va / static_cast<double>(g.n_a) + vb / static_cast<double>(g.n_b));
  return g;
}

std::vector<int64_t> subjects_of(const data::GeometryData& labels, const ClassPair& c, uint8_t split) {
  for (const data::Label& l : labels.labels) {
    if (l.name != c.first) continue;
    int64_t value = -1;
    for (size_t i = 0; i < l.classes.size(); ++i)
      if (l.classes[i] == c.second) value = static_cast<int64_t>(i);
    HF_CHECK(value >= 0, labels.file.string(), ": label '", c.first, "' has no class '", c.second, "'");
    std::vector<int64_t> out;
    for (size_t s = 0; s < l.values.size(); ++s)
      if (l.values[s] == value && labels.split[s] == split) out.push_back(static_cast<int64_t>(s));
    HF_CHECK(!out.empty(), labels.file.string(), ": no subject of ", c.first, "=", c.second, " in split ", int(split));
    return out;
  }
  throw Error(labels.file.string() + ": no label '" + c.first + "'");
}

std::vector<double> pick(const std::vector<double>& v, const std::vector<int64_t>& idx) {
  std::vector<double> out;
  for (int64_t i : idx) out.push_back(v[static_cast<size_t>(i)]);
  return out;
}

}  // namespace

std::pair<std::vector<double>, std::vector<double>> melanin_figures(const Tensor& M, const data::MapData& masks) {
  NoGradGuard ng;
  const Tensor skin = to_dtype(mask_of(masks, "skin"), DType::f32);
  const Tensor beard = to_dtype(mask_of(masks, "beard"), DType::f32);
  const Tensor rest = skin * (1.0 - beard);
  HF_CHECK(M.dim() == 4 && M.size(2) == skin.size(0) && M.size(3) == skin.size(1), "melanin_figures: maps ",
           M.describe(), " do not match the masks at ", masks.res);
  const Tensor mel = select(M, 1, 0);  // [N, R, R]
  auto region_mean = [&](const Tensor& m) { return (sum(mel * m, {1, 2}) / sum(m).item()).to_double_vector(); };
  HF_CHECK(sum(skin).item() > 0 && sum(beard).item() > 0 && sum(rest).item() > 0, masks.file.string(),
           ": the skin or beard mask at ", masks.res, " is empty");
  const std::vector<double> s = region_mean(skin), in = region_mean(beard), out = region_mean(rest);
  std::vector<double> bg(in.size());
  for (size_t i = 0; i < in.size(); ++i) bg[i] = in[i] - out[i];
  return {s, bg};
}

TextureGaps dataset_texture_gaps(const data::MapData& maps, const data::GeometryData& labels, uint8_t split,
                                 const GapClasses& classes) {
  const auto [skin, beard] = melanin_figures(maps.map("M"), maps);
  TextureGaps out;
  out.group = gap_of(pick(skin, subjects_of(labels, classes.group_a, split)),
                     pick(skin, subjects_of(labels, classes.group_b, split)));
  out.beard = gap_of(pick(beard, subjects_of(labels, classes.beard_a, split)),
                     pick(beard, subjects_of(labels, classes.beard_b, split)));
  return out;
}

TextureGaps model_texture_gaps(stylegan2::TextureGenerator& G, const mesh_vae::GeometryGenerator& F,
                               const data::MapData& masks, int64_t count, uint64_t seed, double psi,
                               const GapClasses& classes) {
  HF_CHECK(count >= 2, "texture gaps: at least 2 heads per class, got ", count);
  HF_CHECK(G.resolution == masks.res, "texture gaps: G makes ", G.resolution, "^2 maps, the masks are ", masks.res,
           "^2");
  // The four classes draw from disjoint streams, so even an unconditioned G's two classes are independent draws.
  auto figures = [&](const ClassPair& c, bool beard, uint64_t block) {
    const mesh_vae::SamplingDistribution dist = F.class_sampler().resolve({c});
    std::vector<float> zg, zt;
    for (int64_t i = 0; i < count; ++i) {
      Generator gen(seed, block * static_cast<uint64_t>(count) + static_cast<uint64_t>(i));
      const std::vector<float> z = mesh_vae::sample_latent(dist, 1.0, gen);
      const std::vector<float> t = stylegan2::draw_texture_latent(G.options.z_dim, gen);
      zg.insert(zg.end(), z.begin(), z.end());
      zt.insert(zt.end(), t.begin(), t.end());
    }
    std::vector<double> out;
    const int64_t chunk = 16;
    for (int64_t first = 0; first < count; first += chunk) {
      const int64_t n = std::min(chunk, count - first);
      const auto D = static_cast<size_t>(F.latent_dim()), Z = static_cast<size_t>(G.options.z_dim);
      const Tensor c_t = Tensor::from_vector<float>(
          std::vector<float>(zg.begin() + static_cast<std::ptrdiff_t>(first * D),
                             zg.begin() + static_cast<std::ptrdiff_t>((first + n) * D)),
          {n, F.latent_dim()});
      const Tensor z_t = Tensor::from_vector<float>(
          std::vector<float>(zt.begin() + static_cast<std::ptrdiff_t>(first * Z),
                             zt.begin() + static_cast<std::ptrdiff_t>((first + n) * Z)),
          {n, G.options.z_dim});
      const stylegan2::TextureMaps maps = stylegan2::generate_texture_maps(G, z_t, c_t, psi);
      const auto fig = melanin_figures(maps.melanin_map, masks);
      const std::vector<double>& v = beard ? fig.second : fig.first;
      out.insert(out.end(), v.begin(), v.end());
    }
    return out;
  };
  TextureGaps out;
  out.group = gap_of(figures(classes.group_a, false, 0), figures(classes.group_b, false, 1));
  out.beard = gap_of(figures(classes.beard_a, true, 2), figures(classes.beard_b, true, 3));
  return out;
}

}  // namespace hf::eval
