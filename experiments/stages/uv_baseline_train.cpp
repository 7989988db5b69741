// Stage `uv_baseline`: G and D of the UV-space baseline (spec §8); the step is stylegan2_train.cpp's.
#include "experiments/stages/uv_baseline_train.h"

#include "datasets/dataset/head_dataset.h"
#include "datasets/dataset/map_data.h"
#include "experiments/stages/epochs.h"
#include "experiments/stages/uv_baseline_schema.h"
#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/ops/index_rows.h"
#include "framework/ops/ops.h"
#include "framework/optim/adam_config.h"
#include "framework/train/stage_registry.h"

namespace hf::stages {

namespace {

stylegan2::StyleGan2Options model_options(const Config& cfg) {
  stylegan2::StyleGan2Options o = stylegan2::stylegan2_options().read(cfg.section("model"));
  o.conditioning = "none";
  return o;
}

}  // namespace

UvBaselineData read_uv_baseline_data(const Config& cfg) {
  const std::filesystem::path file = cfg.get_path("data");
  HF_CHECK(!file.empty(), "uv_baseline: no dataset; give data=FILE.h5 (made by headforge prepare --res R)");
  const int64_t res = cfg.get_int("res");
  const data::MapData maps = data::read_map_data(file, res, {"C"});
  const data::GeometryData g = data::read_geometry_data(file);
  UvBaselineData out;
  out.train = maps.indices(0);
  HF_CHECK(!out.train.empty(), "uv_baseline: ", file.string(), " has no training subjects (every /split entry is 1)");
  HF_CHECK(g.tmpl.mesh.has_uvs(), "uv_baseline: the template of ", file.string(),
           " has no UVs, so there is no UV space to make position maps in");
  out.tmpl = g.tmpl;
  {
    NoGradGuard ng;
    const Tensor vertices = index_rows(g.vertices, out.train).contiguous_copy();
    out.encoding = uv_baseline::fit_position_encoding(vertices);
    const Tensor positions = uv_baseline::position_maps(out.tmpl.mesh, vertices, out.encoding, res);
    const Tensor colour = index_rows(maps.map("C"), out.train) * 2.0 - 1.0;
    out.reals = concat({colour, positions}, 1).contiguous_copy();
  }
  const std::string C = "map /maps/" + std::to_string(res) + "/C", V = "/vertices (its position map)";
  check_finite_reals("uv_baseline", file, out.reals, {C, C, C, V, V, V});
  return out;
}

std::unique_ptr<UvBaselineTrainer> UvBaselineTrainer::create(const Config& cfg, train::TrainerOptions options) {
  UvBaselineData d = read_uv_baseline_data(cfg);
  const int64_t epochs = cfg.get_int("train.epochs");
  if (epochs > 0)
    options.steps = epochs * steps_per_epoch(static_cast<int64_t>(d.train.size()), cfg.get_int("train.batch"));
  return std::make_unique<UvBaselineTrainer>(cfg, std::move(options), std::move(d));
}

UvBaselineTrainer::UvBaselineTrainer(const Config& cfg, train::TrainerOptions options, UvBaselineData d)
    : StyleGan2Trainer(cfg, std::move(options), "uv_baseline", d.reals, Tensor()), data_(std::move(d)) {
  model_ = std::make_shared<uv_baseline::UvBaselineGan>(model_options(cfg), cfg.get_int("res"), data_.encoding,
                                                        data_.tmpl, init_);
  attach(*model_, model_->G, model_->pl_mean, {{"D", "r1", model_->D, 0, uv_baseline::kChannels}}, cfg);
}

Tensor UvBaselineTrainer::sample_grid() {
  const auto [fake, real] = grid_images();
  // Rows: real C, G_ema's C, the real position map (xyz as RGB), G_ema's.
  return grid_of({uv_baseline::reflectance_map(real), uv_baseline::reflectance_map(fake),
                  uv_baseline::position_map(real), uv_baseline::position_map(fake)});
}

namespace {

void register_components(TypeRegistry& registry) {
  registry.add("model", uv_baseline::kModelType, uv_baseline_model_schema(),
               "the UV-space StyleGAN2 baseline: G making C and a position map, one D (models/uv_baseline/)");
  register_adam(registry);
}

// create() reads the dataset first: train.epochs becomes train.steps.
const train::StageRegistrar kUvBaselineStage(
    {.name = "uv_baseline",
     .help = "the UV-space StyleGAN2 baseline (C and a UV position map in one pass; paper Table 1 \"Baseline\")",
     .keys = uv_baseline_schema,
     .register_components = register_components,
     .create = UvBaselineTrainer::create,
     .untrained = nullptr});  // not a pipeline stage: --random-init never asks it

}  // namespace

}  // namespace hf::stages
