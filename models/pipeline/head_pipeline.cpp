// The pipeline's inference (paper §3, Fig. 2; layout of the maps in head_pipeline.h).
#include "models/pipeline/head_pipeline.h"

#include <algorithm>

#include "datasets/prepare/frankot_chellappa.h"
#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/ops/ops.h"
#include "models/pix2pix/tiled_inference.h"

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

void check_map(const Tensor& map, int64_t channels, const char* what) {
  HF_CHECK(map.defined() && map.dim() == 3 && map.size(0) == channels && map.size(1) > 0 && map.size(2) > 0, what, " ",
           map.describe(), " should be [", channels, ", H, W]");
}

}  // namespace

std::unique_ptr<HeadPipeline> HeadPipeline::open(const fs::path& pipe) {
  std::unique_ptr<HeadPipeline> p(new HeadPipeline());
  p->path_ = pipeline_file_path(pipe);
  p->file_ = read_pipeline_file(pipe);
  const std::string name = p->path_.string();
  auto checkpoint = [&](const std::string& stage) {
    const fs::path f = p->file_.checkpoint_of(stage);
    std::error_code ec;
    HF_CHECK(fs::is_regular_file(f, ec), "pipeline '", name, "': the ", stage, " checkpoint '", f.string(),
             "' is missing");
    return f;
  };
  p->geometry_ = mesh_vae::GeometryGenerator::open(checkpoint("geometry"));
  p->texture_ = std::make_unique<stylegan2::LoadedTexture>(stylegan2::load_texture_generator(checkpoint("texture")));
  for (const std::string& stage : translator_stage_names()) {
    pix2pix::LoadedTranslator t = pix2pix::load_translator(checkpoint(stage));
    HF_CHECK(t.model->task().stage == stage, "pipeline '", name, "': the ", stage, " checkpoint holds a '",
             t.model->task().stage, "' translator");
    p->translators_.emplace_back(stage, std::move(t));
  }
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

std::vector<int64_t> HeadPipeline::output_resolutions() const { return {translator("reflectance").task().res}; }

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

Tensor HeadPipeline::normal_map(const Tensor& displacement) const {
  check_map(displacement, 1, "normals: the displacement");
  const pix2pix::TranslatorTask& t = translator("displacement").task();
  HF_CHECK(t.texel_cm > 0 && t.res > 0, "pipeline '", path_.string(), "': the displacement translator records no texel "
           "length");
  const double texel = t.texel_cm * static_cast<double>(t.res) / static_cast<double>(displacement.size(2));
  return data::spectral_normals(displacement, texel);
}

Tensor HeadPipeline::derive_from_reflectance(const Tensor& reflectance, DerivedMaps& out) const {
  out.reflectance_C = reflectance;
  out.specular_S = specular_map(reflectance);
  out.displacement = displacement_map(reflectance);
  out.normal_N = normal_map(out.displacement);
  return reflectance;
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
  out.color_A = color_map(melanin_map, skin_tone_alpha);
  derive_from_reflectance(reflectance_map(out.color_A, detail_map), out);
  return out;
}

DerivedMaps HeadPipeline::derive_edit(const DerivedMaps& before, const Tensor& color_map, const Tensor& detail_map,
                                      const Tensor& edited_color_map, const Tensor& edited_detail_map) const {
  const Tensor c0 = reflectance_map(color_map, detail_map), c1 = reflectance_map(edited_color_map, edited_detail_map);
  HF_CHECK(before.reflectance_C.shape() == c0.shape(), "edit: the head's reflectance ", before.reflectance_C.describe(),
           " is not at G_C's output size ", c0.describe(), " (a pipeline with super-resolution: not yet supported)");
  DerivedMaps out;
  out.color_A = edited_color_map;
  out.reflectance_C = clamp(before.reflectance_C + (c1 - c0), 0.0, 1.0);
  out.specular_S = clamp(before.specular_S + (specular_map(c1) - specular_map(c0)), 0.0, 1.0);
  out.displacement = before.displacement + (displacement_map(c1) - displacement_map(c0));
  // N changes by the difference of the normals too, renormalised: a scan's own N keeps what the edit did not touch.
  const Tensor n = before.normal_N + (normal_map(out.displacement) - normal_map(before.displacement));
  out.normal_N = n / sqrt(clamp(sum(n * n, {0}, true), 1e-12, 1e30));
  return out;
}

}  // namespace hf::pipeline
