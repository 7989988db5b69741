// The pipeline's inference (paper §3, Fig. 2; layout of the maps in head_pipeline.h).
#include "models/pipeline/head_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "datasets/prepare/frankot_chellappa.h"
#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/ops/ops.h"
#include "framework/ops/resize_bicubic.h"
#include "models/pix2pix/tiled_inference.h"
#include "models/superres/upscale_image.h"

namespace hf::pipeline {

namespace fs = std::filesystem;

namespace {

// The translator stages a pipeline needs, in the order they run.
const std::vector<std::string>& translator_stage_names() {
  static const std::vector<std::string> names{"skin_tone", "reflectance", "specular", "displacement"};
  return names;
}

Tensor batch_of(const Tensor& map) { return unsqueeze(contiguous(map), 0); }
Tensor first_of(const Tensor& batch) { return contiguous(select(batch, 0, 0)); }

// f() timed into `seconds` under `what`.
template <typename F>
Tensor timed(std::vector<std::pair<std::string, double>>& seconds, const std::string& what, F&& f) {
  const auto start = std::chrono::steady_clock::now();
  Tensor out = f();
  seconds.emplace_back(what, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return out;
}

// The channels of each map the SR chain upscales.
int64_t channels_of(const std::string& map) { return map == "C" ? 3 : 1; }

// [C, r, r] -> [C, R, R] by bicubic resampling, antialiased when shrinking.
Tensor resampled(const Tensor& map, int64_t R) {
  if (map.size(1) == R && map.size(2) == R) return map;
  return first_of(resize_bicubic(batch_of(map), R, R, map.size(1) > R));
}

void check_map(const Tensor& map, int64_t channels, const char* what) {
  HF_CHECK(map.defined() && map.dim() == 3 && map.size(0) == channels && map.size(1) > 0 && map.size(2) > 0, what, " ",
           map.describe(), " should be [", channels, ", H, W]");
}

// A stage's checkpoint, which must exist.
fs::path checkpoint_path(const PipelineFile& file, const PipelineStage& stage, const std::string& name) {
  const fs::path f = (file.dir / stage.checkpoint).lexically_normal();
  std::error_code ec;
  HF_CHECK(fs::is_regular_file(f, ec), "pipeline '", name, "': the ", stage.name, " checkpoint '", f.string(),
           "' is missing");
  return f;
}

}  // namespace

std::unique_ptr<HeadPipeline> HeadPipeline::open(const fs::path& pipe) {
  std::unique_ptr<HeadPipeline> p(new HeadPipeline());
  p->path_ = pipeline_file_path(pipe);
  p->file_ = read_pipeline_file(pipe);
  const std::string name = p->path_.string();
  auto checkpoint = [&](const std::string& stage) {
    p->file_.checkpoint_of(stage);  // hf::Error when the pipeline has no such stage
    return checkpoint_path(p->file_, *p->file_.find(stage), name);
  };
  p->geometry_ = mesh_vae::GeometryGenerator::open(checkpoint("geometry"));
  p->texture_ = std::make_unique<stylegan2::LoadedTexture>(stylegan2::load_texture_generator(checkpoint("texture")));
  for (const std::string& stage : translator_stage_names()) {
    pix2pix::LoadedTranslator t = pix2pix::load_translator(checkpoint(stage));
    HF_CHECK(t.model->task().stage == stage, "pipeline '", name, "': the ", stage, " checkpoint holds a '",
             t.model->task().stage, "' translator");
    p->translators_.emplace_back(stage, std::move(t));
  }
  for (const PipelineStage* s : p->file_.all_of("superres")) {
    superres::LoadedSuperres sr = superres::load_superres(checkpoint_path(p->file_, *s, name));
    for (const std::string& map : superres_map_names())
      HF_CHECK(std::find(sr.task.maps.begin(), sr.task.maps.end(), map) == sr.task.maps.end() ||
                   sr.task.channels == channels_of(map),
               "pipeline '", name, "': the superres stage ", s->name, " takes ", map, " with ", sr.task.channels,
               " channels, expected ", channels_of(map));
    p->superres_networks_.push_back({s->name, sr.task.maps, sr.task.res, sr.spec.scale()});
    p->superres_.push_back(std::move(sr));
  }
  p->levels_ = superres_levels(p->texture_->resolution, p->translator("reflectance").task().res, p->superres_networks_,
                               "pipeline '" + name + "'");
  HF_CHECK(p->texture_->z_g_dim == 0 || p->texture_->z_g_dim == p->geometry_->latent_dim(), "pipeline '", name,
           "': the texture model takes z_g of size ", p->texture_->z_g_dim, ", the geometry model makes ",
           p->geometry_->latent_dim());
  return p;
}

const pix2pix::TranslatorModel& HeadPipeline::translator(const std::string& stage) const {
  for (const auto& [s, t] : translators_)
    if (s == stage) return *t.model;
  HF_FAIL("pipeline '", path_.string(), "': no ", stage, " translator");
}

std::vector<int64_t> HeadPipeline::output_resolutions() const {
  std::vector<int64_t> out{translator("reflectance").task().res};
  for (const SuperresLevel& l : levels_) out.push_back(l.res);
  return out;
}

Tensor HeadPipeline::upscale(const std::string& map, const Tensor& x, int64_t texture_res) const {
  check_map(x, channels_of(map), ("superres: " + map).c_str());
  // At G_C's resolution no SR runs; a map another network wrote larger (the paper's G_En at 1024²) is resampled.
  if (texture_res == output_resolutions().front()) return resampled(x, texture_res);
  Tensor y = x;
  for (const SuperresLevel& level : levels_) {
    if (level.res > texture_res) break;
    if (y.size(1) >= level.res) continue;  // G_En's maps may already be there
    const superres::LoadedSuperres& net = superres_[level.network_for(superres_networks_, map)];
    const auto k = std::find(net.task.maps.begin(), net.task.maps.end(), map) - net.task.maps.begin();
    const double scale = net.task.map_scale[static_cast<size_t>(k)];  // network value = map value / scale
    y = superres::upscale_image(*net.G, resampled(y, level.res / net.spec.scale()) / scale) * scale;
  }
  y = resampled(y, texture_res);
  return map == "displacement" ? y : clamp(y, 0.0, 1.0);
}

Tensor HeadPipeline::color_map(const Tensor& melanin_map, double skin_tone_alpha) const {
  check_map(melanin_map, 3, "G_A: the melanin map M");
  const Tensor plane = Tensor::full({1, 1, melanin_map.size(1), melanin_map.size(2)}, skin_tone_alpha);  // raw alpha
  return first_of(translator("skin_tone").translate(concat({batch_of(melanin_map), plane}, 1)));
}

Tensor HeadPipeline::reflectance_map(const Tensor& color_map, const Tensor& detail_map) const {
  check_map(color_map, 3, "G_C: the colour map A");
  check_map(detail_map, 1, "G_C: the detail map H");
  HF_CHECK(color_map.size(1) == detail_map.size(1) && color_map.size(2) == detail_map.size(2), "G_C: A ",
           color_map.describe(), " and H ", detail_map.describe(), " differ in size");
  return first_of(translator("reflectance").translate(concat({batch_of(color_map), batch_of(detail_map)}, 1)));
}

Tensor HeadPipeline::specular_map(const Tensor& reflectance) const {
  check_map(reflectance, 3, "G_Es: the reflectance C");
  return first_of(translator("specular").translate(batch_of(reflectance)));
}

Tensor HeadPipeline::displacement_map(const Tensor& reflectance) const {
  check_map(reflectance, 3, "G_En: the reflectance C");
  const pix2pix::TranslatorModel& g = translator("displacement");
  const Tensor x = g.at_trained_resolution(batch_of(reflectance));
  const int64_t patch = g.task().patch, side = std::min(x.size(2), x.size(3));
  // Trained on patch^2 crops (§3.4): run on overlapping tiles of that size, cross-faded over a quarter of a tile.
  if (patch <= 0 || side <= patch) return first_of(g.translate_as_is(x));
  return first_of(pix2pix::tiled_apply(x, patch, patch / 4, [&](const Tensor& t) { return g.translate_as_is(t); }));
}

Tensor HeadPipeline::normal_map(const Tensor& displacement, double texel_cm) const {
  check_map(displacement, 1, "normals: the displacement");
  if (texel_cm > 0) return data::spectral_normals(displacement, texel_cm);
  const pix2pix::TranslatorTask& t = translator("displacement").task();
  HF_CHECK(t.texel_cm > 0 && t.res > 0, "pipeline '", path_.string(), "': the displacement translator records no texel "
           "length");
  const double texel = t.texel_cm * static_cast<double>(t.res) / static_cast<double>(displacement.size(2));
  return data::spectral_normals(displacement, texel);
}

void HeadPipeline::upscale_maps(DerivedMaps& m, int64_t texture_res, double texel_cm) const {
  check_texture_res(texture_res);
  auto& t = m.seconds;
  m.reflectance_C = timed(t, "SR C", [&] { return upscale("C", m.reflectance_C, texture_res); });
  m.specular_S = timed(t, "SR S", [&] { return upscale("S", m.specular_S, texture_res); });
  m.displacement = timed(t, "SR displacement", [&] { return upscale("displacement", m.displacement, texture_res); });
  m.normal_N = timed(t, "normals", [&] { return normal_map(m.displacement, texel_cm); });
}

void HeadPipeline::check_texture_res(int64_t texture_res) const {
  const std::vector<int64_t> reach = output_resolutions();
  std::vector<std::string> names;
  for (int64_t r : reach) names.push_back(std::to_string(r));
  HF_CHECK(std::find(reach.begin(), reach.end(), texture_res) != reach.end(), "--texture-res ", texture_res,
           ": the pipeline '", path_.string(), "' writes maps at ", join(names, ", "));
}

DerivedMaps HeadPipeline::derive(const Tensor& melanin_map, const Tensor& detail_map, double skin_tone_alpha,
                                 int64_t texture_res) const {
  check_texture_res(texture_res);
  DerivedMaps out;
  out.color_A = timed(out.seconds, "G_A", [&] { return color_map(melanin_map, skin_tone_alpha); });
  out.reflectance_C = timed(out.seconds, "G_C", [&] { return reflectance_map(out.color_A, detail_map); });
  out.specular_S = timed(out.seconds, "G_Es", [&] { return specular_map(out.reflectance_C); });
  out.displacement = timed(out.seconds, "G_En", [&] { return displacement_map(out.reflectance_C); });
  upscale_maps(out, texture_res);
  return out;
}

DerivedMaps HeadPipeline::derive_edit(const DerivedMaps& before, const Tensor& color_map, const Tensor& detail_map,
                                      const Tensor& edited_color_map, const Tensor& edited_detail_map) const {
  const int64_t R = before.reflectance_C.size(1);
  check_texture_res(R);
  const Tensor c0 = reflectance_map(color_map, detail_map), c1 = reflectance_map(edited_color_map, edited_detail_map);
  const Tensor C0 = upscale("C", c0, R);
  HF_CHECK(before.reflectance_C.shape() == C0.shape(), "edit: the head's reflectance ", before.reflectance_C.describe(),
           " is not at the pipeline's ", R, "² output ", C0.describe());
  // Each map's change through its network and the SR chain: zero where the edit does not reach.
  auto change = [&](const std::string& map, const Tensor& net0, const Tensor& net1) {
    return upscale(map, net1, R) - upscale(map, net0, R);
  };
  DerivedMaps out;
  out.color_A = edited_color_map;
  out.reflectance_C = clamp(before.reflectance_C + (upscale("C", c1, R) - C0), 0.0, 1.0);
  out.specular_S = clamp(before.specular_S + change("S", specular_map(c0), specular_map(c1)), 0.0, 1.0);
  out.displacement = before.displacement + change("displacement", displacement_map(c0), displacement_map(c1));
  // N changes by the difference of the normals too, renormalised: a scan's own N keeps what the edit did not touch.
  // Texels the edit does not reach keep the head's N bit for bit; the others move by the normals' difference.
  const std::vector<float> d = (normal_map(out.displacement) - normal_map(before.displacement)).contiguous_copy()
                                   .to_vector<float>();
  std::vector<float> n = to_dtype(before.normal_N, DType::f32).contiguous_copy().to_vector<float>();
  const size_t P = n.size() / 3;
  for (size_t p = 0; p < P; ++p) {
    if (d[p] == 0.f && d[P + p] == 0.f && d[2 * P + p] == 0.f) continue;
    float v[3], len = 0.f;
    for (size_t c = 0; c < 3; ++c) {
      v[c] = n[c * P + p] + d[c * P + p];  // assigned first: reading v[c] in the same expression was unsequenced
      len += v[c] * v[c];
    }
    len = std::sqrt(std::max(len, 1e-12f));
    for (size_t c = 0; c < 3; ++c) n[c * P + p] = v[c] / len;
  }
  out.normal_N = Tensor::from_vector<float>(n, before.normal_N.shape());
  return out;
}

}  // namespace hf::pipeline
