// headforge eval texture-gaps --texture CKPT --data FILE.h5 [--geometry CKPT]: whether the texture generator's M
// follows geometry (paper §3.2; issue 11 "Figures"; eval/texture_gaps.h): the group gap (mean melanin over the skin
// of ethnicity g6 minus g1 heads) and the beard gap (beard-inside minus outside melanin, male minus female heads) on
// the dataset's own M maps of the training split and on G_ema's heads from F's class samples.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "eval/texture_gaps.h"
#include "framework/core/error.h"
#include "models/mesh_vae/class_statistics.h"
#include "models/stylegan2/texture_checkpoint.h"

namespace hf::cli {

namespace {

struct EvalTextureOptions {
  std::string texture, geometry, data;
  std::string group_a = "ethnicity=g1", group_b = "ethnicity=g6", beard_a = "gender=female", beard_b = "gender=male";
  int64_t count = 64;
  uint64_t seed = 0;
  double psi = 1.0;
  bool json = false;
};

nlohmann::ordered_json gap_json(const eval::Gap& g) {
  return {{"a", g.a}, {"b", g.b}, {"gap", g.gap}, {"se", g.se}, {"n_a", g.n_a}, {"n_b", g.n_b}};
}

void eval_texture_gaps(const EvalTextureOptions& o) {
  stylegan2::LoadedTexture tex = stylegan2::load_texture_generator(o.texture);
  const std::string geometry = !o.geometry.empty() ? o.geometry : std::string();
  HF_CHECK(!geometry.empty(), "--geometry: the geometry model whose class samples condition the heads is required "
                              "(also for an unconditioned texture model, whose heads then ignore z_g)");
  const auto F = mesh_vae::GeometryGenerator::open(geometry);
  HF_CHECK(tex.z_g_dim == 0 || tex.z_g_dim == F->latent_dim(), "--texture '", o.texture, "' takes z_g of size ",
           tex.z_g_dim, " but --geometry '", geometry, "' makes ", F->latent_dim());
  const data::MapData maps = data::read_map_data(o.data, tex.resolution, {"M"});
  const data::GeometryData labels = data::read_geometry_data(o.data);
  eval::GapClasses c;
  c.group_a = mesh_vae::parse_class_flag(o.group_a, "--group-a");
  c.group_b = mesh_vae::parse_class_flag(o.group_b, "--group-b");
  c.beard_a = mesh_vae::parse_class_flag(o.beard_a, "--beard-a");
  c.beard_b = mesh_vae::parse_class_flag(o.beard_b, "--beard-b");
  const eval::TextureGaps data_gaps = eval::dataset_texture_gaps(maps, labels, 0, c);
  const eval::TextureGaps model_gaps = eval::model_texture_gaps(*tex.G, *F, maps, o.count, o.seed, o.psi, c);
  if (o.json) {
    nlohmann::ordered_json j = {{"metric", "texture-gaps"},
                                {"texture", o.texture},
                                {"texture_params_sha256", tex.params_sha256},
                                {"conditioning", tex.options.conditioning},
                                {"geometry", geometry},
                                {"data", o.data},
                                {"synthetic", maps.synthetic},
                                {"count", o.count},
                                {"seed", o.seed},
                                {"truncation", o.psi},
                                {"group", {{"a", o.group_a}, {"b", o.group_b}}},
                                {"beard", {{"a", o.beard_a}, {"b", o.beard_b}}},
                                {"dataset", {{"group_gap", gap_json(data_gaps.group)},
                                             {"beard_gap", gap_json(data_gaps.beard)}}},
                                {"model", {{"group_gap", gap_json(model_gaps.group)},
                                           {"beard_gap", gap_json(model_gaps.beard)}}}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  auto line = [](const char* what, const eval::Gap& g) {
    std::printf("  %-22s %+.4f +- %.4f  (A %.4f, n %lld; B %.4f, n %lld)\n", what, g.gap, g.se, g.a,
                static_cast<long long>(g.n_a), g.b, static_cast<long long>(g.n_b));
  };
  std::printf("texture gaps of %s (conditioning %s)%s\n", o.texture.c_str(), tex.options.conditioning.c_str(),
              maps.synthetic ? " on a SYNTHETIC dataset" : "");
  std::printf(" group gap: mean melanin over the skin, %s minus %s\n", o.group_b.c_str(), o.group_a.c_str());
  line("dataset (train split)", data_gaps.group);
  line("model", model_gaps.group);
  std::printf(" beard gap: melanin inside minus outside the beard mask, %s minus %s\n", o.beard_b.c_str(),
              o.beard_a.c_str());
  line("dataset (train split)", data_gaps.beard);
  line("model", model_gaps.beard);
}

}  // namespace

void register_eval_texture(CLI::App* eval) {
  auto o = std::make_shared<EvalTextureOptions>();
  CLI::App* sub = eval->add_subcommand(
      "texture-gaps", "Texture: does M follow geometry? Group and beard melanin gaps of G_ema's heads from the "
                      "geometry model's class samples, beside the dataset's own");
  sub->add_option("--texture", o->texture, "A texture checkpoint (headforge train configs/*/texture.yaml)")->required();
  sub->add_option("--geometry", o->geometry, "The geometry model F whose class samples give the heads' z_g")
      ->required();
  sub->add_option("--data", o->data, "The prepared dataset (its M maps, masks and labels at G's resolution)")
      ->required();
  sub->add_option("--count", o->count, "Heads per class")->capture_default_str();
  sub->add_option("--seed", o->seed, "Random seed (head i of the k-th class: stream (seed, k count + i))")->capture_default_str();
  sub->add_option("--truncation", o->psi, "Texture truncation psi")->capture_default_str();
  sub->add_option("--group-a", o->group_a, "label=value of the group gap's first class")->capture_default_str();
  sub->add_option("--group-b", o->group_b, "label=value of the group gap's second class")->capture_default_str();
  sub->add_option("--beard-a", o->beard_a, "label=value of the beard gap's first class")->capture_default_str();
  sub->add_option("--beard-b", o->beard_b, "label=value of the beard gap's second class")->capture_default_str();
  sub->add_flag("--json", o->json, "Print JSON on stdout instead of text");
  sub->callback([o] { eval_texture_gaps(*o); });
}

}  // namespace hf::cli
