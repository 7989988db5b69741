// Stage `texture`: G, D_M, D_H and D_MH (paper §3.2; spec §3.5); the step is stylegan2_train.cpp's.
#include "experiments/stages/texture_train.h"
#include "experiments/stages/stage_options.h"

#include "datasets/dataset/head_dataset.h"
#include "experiments/stages/epochs.h"
#include "experiments/stages/texture_schema.h"
#include "framework/core/error.h"
#include "framework/ops/index_rows.h"
#include "framework/ops/ops.h"
#include "framework/optim/adam_config.h"
#include "framework/train/stage_registry.h"
#include "models/mesh_vae/geometry_generator.h"

namespace hf::stages {

namespace {

stylegan2::StyleGan2Options model_options(const Config& cfg) {
  return stylegan2::stylegan2_options().read(cfg.section("model"));
}

}  // namespace

TextureData read_texture_data(const Config& cfg) {
  const std::filesystem::path file = cfg.get_path("data");
  HF_CHECK(!file.empty(), "texture: no dataset; give data=FILE.h5 (made by headforge prepare --res R)");
  const int64_t res = cfg.get_int("res");
  TextureData out;
  out.maps = data::read_map_data(file, res, {"M", "H"});
  out.train = out.maps.indices(0);
  HF_CHECK(!out.train.empty(), "texture: ", file.string(), " has no training subjects (every /split entry is 1)");
  {
    NoGradGuard ng;
    const Tensor both = concat({out.maps.map("M"), out.maps.map("H")}, 1);
    out.reals = (index_rows(both, out.train) * 2.0 - 1.0).contiguous_copy();
  }
  const std::string M = "map /maps/" + std::to_string(res) + "/M", H = "map /maps/" + std::to_string(res) + "/H";
  check_finite_reals("texture", file, out.reals, {M, M, M, H});
  if (!model_options(cfg).conditioned()) return out;
  const std::filesystem::path geo = cfg.get_path("geometry");
  HF_CHECK(!geo.empty(), "texture: model.conditioning is zg but no geometry model is given; pass geometry=CKPT (a "
                         "checkpoint of stage geometry) or model.conditioning=none");
  const auto F = mesh_vae::GeometryGenerator::open(geo);
  HF_CHECK(F->template_hash() == out.maps.template_hash, "texture: the geometry model ", geo.string(),
           " was trained on template ", F->template_hash(), " but the dataset ", file.string(), " has template ",
           out.maps.template_hash);
  const data::GeometryData g = data::read_geometry_data(file);
  out.z_g = F->encode_means(index_rows(g.vertices, out.train)).contiguous_copy();
  out.geometry_params_sha256 = F->params_sha256();
  return out;
}

std::unique_ptr<TextureTrainer> TextureTrainer::create(const Config& cfg, train::TrainerOptions options) {
  TextureData d = read_texture_data(cfg);
  const int64_t epochs = cfg.get_int("train.epochs");
  const auto n = static_cast<int64_t>(d.train.size());
  const int64_t batch = cfg.get_int("train.batch");
  if (epochs > 0) options.steps = epochs * steps_per_epoch(n, batch);
  return std::make_unique<TextureTrainer>(cfg, std::move(options), std::move(d));
}

TextureTrainer::TextureTrainer(const Config& cfg, train::TrainerOptions options, TextureData d)
    : StyleGan2Trainer(cfg, std::move(options), "texture", d.reals, d.z_g), data_(std::move(d)) {
  const stylegan2::StyleGan2Options opt = model_options(cfg);
  const int64_t z_g_dim = data_.z_g.defined() ? data_.z_g.size(1) : 0;
  model_ = std::make_shared<stylegan2::TextureGan>(opt, cfg.get_int("res"), z_g_dim, data_.geometry_params_sha256,
                                                   init_);
  attach(*model_, model_->G, model_->pl_mean,
         {{"D_M", "r1_M", model_->D_M, 0, 3}, {"D_H", "r1_H", model_->D_H, 3, 1}, {"D_MH", "r1_MH", model_->D_MH, 0, 4}},
         cfg);
}

Tensor TextureTrainer::sample_grid() {
  const auto [fake, real] = grid_images();
  const int64_t n = fake.size(0), R = fake.size(2);
  auto grey = [&](const Tensor& t) { return expand(stylegan2::detail_map(t), {n, 3, R, R}); };
  // Rows: real M, G_ema's M (three channels as RGB), real H, G_ema's H (grey).
  return grid_of({stylegan2::melanin_map(real), stylegan2::melanin_map(fake), grey(real), grey(fake)});
}

namespace {

void register_components(TypeRegistry& registry) {
  registry.add("model", stylegan2::kModelType, stylegan2_schema(),
               "the geometry-conditioned StyleGAN2 G with D_M, D_H, D_MH (models/stylegan2/)");
  register_adam(registry);
}

// create() reads the dataset first: train.epochs becomes train.steps.
// --random-init: G and the discriminators with fresh weights, G_ema their copy; conditioned on the z_g size of the
// geometry model `geometry=` names (the pipeline's own F), without reading a dataset.
train::UntrainedModel untrained_texture(const Config& cfg) {
  const stylegan2::StyleGan2Options opt = model_options(cfg);
  int64_t z_g_dim = 0;
  std::string geometry_sha;
  if (opt.conditioned()) {
    const std::filesystem::path geo = cfg.get_path("geometry");
    HF_CHECK(!geo.empty(), "texture: model.conditioning is zg but no geometry model is given; pass geometry=CKPT");
    const auto F = mesh_vae::GeometryGenerator::open(geo);
    z_g_dim = F->latent_dim();
    geometry_sha = F->params_sha256();
  }
  const int64_t res = cfg.get_int("res");
  Generator init(seed_of(cfg), 1);  // DatasetTrainer's init stream
  auto gan = std::make_shared<stylegan2::TextureGan>(opt, res, z_g_dim, geometry_sha, init);
  Generator unused(0, 0);
  auto ema = std::make_shared<stylegan2::TextureEma>(std::make_shared<stylegan2::TextureGenerator>(opt, res, z_g_dim,
                                                                                                   unused));
  ema->G->load_state_dict(gan->G->state_dict());
  return {gan, ema};
}

const train::StageRegistrar kTextureStage(
    {.name = "texture",
     .help = "the texture generator G (M and H maps, StyleGAN2 conditioned on the geometry latent z_g)",
     .keys = texture_schema,
     .register_components = register_components,
     .create = TextureTrainer::create,
     .untrained = untrained_texture});

}  // namespace

}  // namespace hf::stages
