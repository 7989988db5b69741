// Stage `texture`: training G, D_M, D_H and D_MH (paper §3.2; spec §3.5; stylegan2-ada-pytorch training/loss.py).
#include "experiments/stages/texture_train.h"

#include <cmath>

#include "datasets/dataset/head_dataset.h"
#include "experiments/stages/epochs.h"
#include "experiments/stages/texture_schema.h"
#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/ops/ops.h"
#include "framework/optim/adam_config.h"
#include "framework/train/stage_registry.h"
#include "losses/gan.h"
#include "losses/path_length.h"
#include "losses/r1.h"
#include "models/mesh_vae/geometry_generator.h"

namespace hf::stages {

namespace {

using stylegan2::Discriminator;

uint64_t seed_of(const Config& cfg) { return static_cast<uint64_t>(cfg.get_int("run.seed")); }

stylegan2::StyleGan2Options model_options(const Config& cfg) {
  return stylegan2::stylegan2_options().read(cfg.section("model"));
}

Tensor index_rows(const Tensor& t, const std::vector<int64_t>& idx) {
  return index_select(t, 0, Tensor::from_vector<int64_t>(idx, {static_cast<int64_t>(idx.size())}));
}

// The channels a discriminator sees: D_M the three of M, D_H the one of H, D_MH all four.
Tensor view_of(const Tensor& img, int which) {
  if (which == 0) return stylegan2::melanin_map(img);
  if (which == 1) return stylegan2::detail_map(img);
  return img;
}

void check_finite_maps(const data::MapData& d, const Tensor& reals) {
  const Tensor r = reals.contiguous_copy();
  const float* p = r.data<float>();
  const int64_t per = r.numel() / r.size(0);
  for (int64_t s = 0; s < r.size(0); ++s)
    for (int64_t i = 0; i < per; ++i)
      HF_CHECK(std::isfinite(p[s * per + i]), "texture: ", d.file.string(), ": map /maps/", d.res, "/",
               i < 3 * per / 4 ? "M" : "H", " of training subject ", s, " holds ", p[s * per + i]);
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
  check_finite_maps(out.maps, out.reals);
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
    : DatasetTrainer(std::move(options), seed_of(cfg), static_cast<int64_t>(d.train.size())),
      data_(std::move(d)),
      batch_(cfg.get_int("train.batch")),
      r1_gamma_(cfg.get_double("loss.r1_gamma")),
      pl_weight_(cfg.get_double("loss.pl_weight")),
      pl_decay_(cfg.get_double("loss.pl_decay")),
      style_mixing_(cfg.get_double("loss.style_mixing")),
      ema_beta_(beta_from_half_life(batch_, cfg.get_double("ema.kimg") * 1000.0)),
      r1_interval_(cfg.get_int("loss.r1_interval")),
      pl_interval_(cfg.get_int("loss.pl_interval")),
      pl_shrink_(cfg.get_int("loss.pl_batch_shrink")) {
  const stylegan2::StyleGan2Options opt = model_options(cfg);
  const int64_t group = std::min(opt.mbstd_group, batch_);
  HF_CHECK(batch_ % group == 0, "texture: train.batch ", batch_, " is not a multiple of model.mbstd_group ",
           opt.mbstd_group);
  const int64_t res = cfg.get_int("res");
  const int64_t z_g_dim = data_.z_g.defined() ? data_.z_g.size(1) : 0;
  model_ = std::make_shared<stylegan2::TextureGan>(opt, res, z_g_dim, data_.geometry_params_sha256, init_);
  Generator unused(0, 0);  // G_ema's initial weights are the source's (EMA copies them)
  ema_holder_ = std::make_shared<stylegan2::TextureEma>(
      std::make_shared<stylegan2::TextureGenerator>(opt, res, model_->z_g_dim, unused));
  ema_ = std::make_unique<EMA>(model_->G, ema_holder_->G);
  const AdamOptions base = adam_options(cfg.section("optim"));
  const AdamOptions g_opt = pl_weight_ > 0 ? base.lazy_regularization(static_cast<int>(pl_interval_)) : base;
  const AdamOptions d_opt = r1_gamma_ > 0 ? base.lazy_regularization(static_cast<int>(r1_interval_)) : base;
  adam_G_ = std::make_unique<Adam>(model_->G->parameters(), g_opt);
  adam_D_M_ = std::make_unique<Adam>(model_->D_M->parameters(), d_opt);
  adam_D_H_ = std::make_unique<Adam>(model_->D_H->parameters(), d_opt);
  adam_D_MH_ = std::make_unique<Adam>(model_->D_MH->parameters(), d_opt);
  // The sample grid: the first 4 training subjects' real maps, and G_ema's for their z_g with fixed z_t.
  Generator grid(seed_of(cfg), 31);
  const int64_t n = 4;
  grid_z_ = Tensor::randn({n, opt.z_dim}, grid);
  std::vector<int64_t> idx;
  for (int64_t i = 0; i < n; ++i) idx.push_back(i % data_.reals.size(0));
  grid_real_ = index_rows(data_.reals, idx).contiguous_copy();
  if (data_.z_g.defined()) grid_c_ = index_rows(data_.z_g, idx).contiguous_copy();
}

std::vector<std::pair<std::string, Optimizer*>> TextureTrainer::optimizers() {
  return {{"G", adam_G_.get()}, {"D_M", adam_D_M_.get()}, {"D_H", adam_D_H_.get()}, {"D_MH", adam_D_MH_.get()}};
}

Tensor TextureTrainer::draw_z(int64_t n) { return Tensor::randn({n, model_->options.z_dim}, noise_); }

Tensor TextureTrainer::draw_labels(int64_t n) {
  if (!data_.z_g.defined()) return Tensor();
  std::vector<int64_t> idx;
  for (int64_t i = 0; i < n; ++i) idx.push_back(static_cast<int64_t>(noise_.below(data_.z_g.size(0))));
  return index_rows(data_.z_g, idx);
}

std::pair<Tensor, Tensor> TextureTrainer::run_generator(const Tensor& z, const Tensor& c) {
  stylegan2::TextureGenerator& G = *model_->G;
  Tensor ws = G.map(z, c, 1.0, true);
  const int64_t num_ws = G.num_ws();
  if (style_mixing_ > 0 && num_ws > 1) {
    const auto cutoff = 1 + static_cast<int64_t>(noise_.below(static_cast<uint64_t>(num_ws - 1)));
    if (noise_.uniform() < style_mixing_) {
      const Tensor other = G.map(draw_z(z.size(0)), c, 1.0, false);
      ws = concat({slice(ws, 1, 0, cutoff), slice(other, 1, cutoff, num_ws)}, 1);
    }
  }
  const Tensor img = G.synthesize(ws, stylegan2::Noise{stylegan2::NoiseMode::random, &noise_});
  return {ws, img};
}

void TextureTrainer::step_network(Module& net, Optimizer& opt, const std::string& name, const Tensor& loss) {
  check_loss(name, loss);
  model_->zero_grad();
  const std::vector<Tensor> params = net.parameters();
  const Tensors g = grad({loss}, params, {}, false, std::nullopt, true);
  for (size_t i = 0; i < params.size(); ++i)
    if (g[i].defined()) Tensor(params[i]).set_grad(g[i]);
  check_gradients(*model_);
  opt.step();
}

train::StepResult TextureTrainer::train_step() {
  const int64_t B = batch_;
  const std::vector<int64_t> idx = sampler_.next(B);
  const Tensor real = index_rows(data_.reals, idx);
  const Tensor c_real = data_.z_g.defined() ? index_rows(data_.z_g, idx) : Tensor();
  Discriminator* Ds[3] = {model_->D_M.get(), model_->D_H.get(), model_->D_MH.get()};
  Optimizer* Dopt[3] = {adam_D_M_.get(), adam_D_H_.get(), adam_D_MH_.get()};
  const char* Dname[3] = {"D_M", "D_H", "D_MH"};
  const char* r1_name[3] = {"r1_M", "r1_H", "r1_MH"};
  train::StepResult r;

  // Gmain: G fools all three discriminators.
  {
    const Tensor c = draw_labels(B);
    const Tensor img = run_generator(draw_z(B), c).second;
    Tensor loss;
    for (int k = 0; k < 3; ++k) {
      const Tensor l = losses::nonsaturating_generator_loss(Ds[k]->forward(view_of(img, k), c));
      loss = loss.defined() ? loss + l : l;
    }
    step_network(*model_->G, *adam_G_, "G", loss);
    r.losses.emplace_back("G", loss.item());
  }
  // Greg: path length on a smaller batch, gain pl_interval.
  if (pl_weight_ > 0 && step() % pl_interval_ == 0) {
    const int64_t n = std::max<int64_t>(B / pl_shrink_, 1);
    const Tensor c = draw_labels(n);
    const Tensor ws = run_generator(draw_z(n), c).first;
    stylegan2::TextureGenerator& G = *model_->G;
    const losses::PathLength pl = losses::path_length_penalty(
        [&](const Tensor& w) { return G.synthesize(w, stylegan2::Noise{stylegan2::NoiseMode::random, &noise_}); },
        ws, model_->pl_mean.item(), pl_decay_, noise_);
    {
      NoGradGuard ng;
      model_->pl_mean.fill_(pl.mean);
    }
    const Tensor pen = mean(pl.penalty);
    step_network(*model_->G, *adam_G_, "pl", pen * (pl_weight_ * static_cast<double>(pl_interval_)));
    r.losses.emplace_back("pl", pen.item());
  }
  // Dmain and Dreg of each discriminator, on one fake batch.
  Tensor fake, c_fake;
  {
    NoGradGuard ng;
    c_fake = draw_labels(B);
    fake = run_generator(draw_z(B), c_fake).second.detach();
  }
  const bool r1_now = r1_gamma_ > 0 && step() % r1_interval_ == 0;
  std::vector<std::pair<std::string, double>> r1_values;
  for (int k = 0; k < 3; ++k) {
    Discriminator& D = *Ds[k];
    const Tensor loss = losses::nonsaturating_discriminator_loss(D.forward(view_of(fake, k), c_fake),
                                                                 D.forward(view_of(real, k), c_real));
    step_network(D, *Dopt[k], Dname[k], loss);
    r.losses.emplace_back(Dname[k], loss.item());
    if (r1_now) {
      const Tensor pen =
          mean(losses::r1_penalty([&](const Tensor& x) { return D.forward(x, c_real); }, view_of(real, k)));
      step_network(D, *Dopt[k], r1_name[k], pen * (r1_gamma_ / 2 * static_cast<double>(r1_interval_)));
      r1_values.emplace_back(r1_name[k], pen.item());
    }
  }
  r.losses.insert(r.losses.end(), r1_values.begin(), r1_values.end());
  model_->zero_grad();
  ema_->update(ema_beta_);
  r.images = B;
  return r;
}

Tensor TextureTrainer::sample_grid() {
  NoGradGuard ng;
  stylegan2::TextureGenerator& G = *ema_holder_->G;
  const Tensor img = G.forward(grid_z_, grid_c_, 1.0, stylegan2::Noise{stylegan2::NoiseMode::constant, nullptr});
  const int64_t n = img.size(0), R = img.size(2);
  const Tensor fake = clamp((img + 1.0) * 0.5, 0.0, 1.0), real = clamp((grid_real_ + 1.0) * 0.5, 0.0, 1.0);
  auto grey = [&](const Tensor& t) { return expand(stylegan2::detail_map(t), {n, 3, R, R}); };
  // Rows: real M, G_ema's M (three channels as RGB), real H, G_ema's H (grey); [4, n, 3, R, R].
  const Tensor rows = stack({stylegan2::melanin_map(real), stylegan2::melanin_map(fake), grey(real), grey(fake)}, 0);
  return reshape(contiguous(permute(rows, {2, 0, 3, 1, 4})), {3, 4 * R, n * R});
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
