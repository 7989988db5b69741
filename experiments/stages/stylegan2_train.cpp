// The StyleGAN2 stages' shared training step (spec §3.5, §8; stylegan2-ada-pytorch training/loss.py StyleGAN2Loss).
#include "experiments/stages/stylegan2_train.h"
#include "experiments/stages/stage_options.h"

#include <cmath>

#include "experiments/stages/epochs.h"
#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/ops/index_rows.h"
#include "framework/ops/ops.h"
#include "framework/optim/adam_config.h"
#include "losses/gan.h"
#include "losses/path_length.h"
#include "losses/r1.h"

namespace hf::stages {

namespace {

// The channels a critic judges (all of them: the image itself).
Tensor view_of(const Tensor& img, const StyleGan2Critic& c) {
  if (c.first_channel == 0 && c.channels == img.size(1)) return img;
  return slice(img, 1, c.first_channel, c.first_channel + c.channels);
}

}  // namespace

void add_stylegan2_training_keys(Schema& s, const std::string& optim_help) {
  s.add(TypedSection{.key = "optim", .kind = "optim", .default_type = "adam", .help = optim_help});
  s.add(KeySpec::number("loss.r1_gamma", 10.0, "R1 weight gamma (each discriminator's penalty is gamma/2 |grad|^2)")
            .at_least(0));
  s.add(KeySpec::integer("loss.r1_interval", 16, "lazy R1: on discriminator steps 0, k, 2k, ... with gain k")
            .at_least(1));
  s.add(KeySpec::number("loss.pl_weight", 2.0, "path-length weight (0: off)").at_least(0));
  s.add(KeySpec::integer("loss.pl_interval", 4, "lazy path length: on generator steps 0, k, 2k, ... with gain k")
            .at_least(1));
  s.add(KeySpec::integer("loss.pl_batch_shrink", 2, "the path-length term runs on batch / this").at_least(1));
  s.add(KeySpec::number("loss.pl_decay", 0.01, "decay of the path-length running mean").at_least(0).at_most(1));
  s.add(KeySpec::number("loss.style_mixing", 0.9, "style-mixing probability").at_least(0).at_most(1));
  s.add(KeySpec::number("ema.kimg", 10.0, "half-life of G_ema in thousands of images").above(0));
  s.add(train_epochs_key());
}

void check_finite_reals(const std::string& stage, const std::filesystem::path& file, const Tensor& reals,
                        const std::vector<std::string>& sources) {
  const Tensor r = reals.contiguous_copy();
  const float* p = r.data<float>();
  const int64_t per = r.numel() / r.size(0), plane = per / r.size(1);
  for (int64_t s = 0; s < r.size(0); ++s)
    for (int64_t i = 0; i < per; ++i)
      HF_CHECK(std::isfinite(p[s * per + i]), stage, ": ", file.string(), ": ",
               sources.at(static_cast<size_t>(i / plane)), " of training subject ", s, " holds ", p[s * per + i]);
}

StyleGan2Trainer::StyleGan2Trainer(const Config& cfg, train::TrainerOptions options, std::string stage, Tensor reals,
                                   Tensor labels)
    : DatasetTrainer(std::move(options), seed_of(cfg), reals.size(0)),
      stage_(std::move(stage)),
      reals_(std::move(reals)),
      labels_(std::move(labels)),
      batch_(cfg.get_int("train.batch")),
      r1_gamma_(cfg.get_double("loss.r1_gamma")),
      pl_weight_(cfg.get_double("loss.pl_weight")),
      pl_decay_(cfg.get_double("loss.pl_decay")),
      style_mixing_(cfg.get_double("loss.style_mixing")),
      ema_beta_(beta_from_half_life(batch_, cfg.get_double("ema.kimg") * 1000.0)),
      r1_interval_(cfg.get_int("loss.r1_interval")),
      pl_interval_(cfg.get_int("loss.pl_interval")),
      pl_shrink_(cfg.get_int("loss.pl_batch_shrink")) {}

void StyleGan2Trainer::attach(Module& model, std::shared_ptr<stylegan2::TextureGenerator> G, Tensor pl_mean,
                              std::vector<StyleGan2Critic> critics, const Config& cfg) {
  const stylegan2::StyleGan2Options& opt = G->options;
  const int64_t group = std::min(opt.mbstd_group, batch_);
  HF_CHECK(batch_ % group == 0, stage_, ": train.batch ", batch_, " is not a multiple of model.mbstd_group ",
           opt.mbstd_group);
  model_ = &model;
  G_ = std::move(G);
  pl_mean_ = std::move(pl_mean);
  critics_ = std::move(critics);
  Generator unused(0, 0);  // G_ema's initial weights are the source's (EMA copies them)
  ema_holder_ = std::make_shared<stylegan2::TextureEma>(std::make_shared<stylegan2::TextureGenerator>(
      opt, G_->resolution, G_->c_dim, unused, DType::f32, G_->img_channels));
  ema_ = std::make_unique<EMA>(G_, ema_holder_->G);
  const AdamOptions base = adam_options(cfg.section("optim"));
  const AdamOptions g_opt = pl_weight_ > 0 ? base.lazy_regularization(static_cast<int>(pl_interval_)) : base;
  const AdamOptions d_opt = r1_gamma_ > 0 ? base.lazy_regularization(static_cast<int>(r1_interval_)) : base;
  adam_G_ = std::make_unique<Adam>(G_->parameters(), g_opt);
  for (const StyleGan2Critic& c : critics_) adam_D_.push_back(std::make_unique<Adam>(c.D->parameters(), d_opt));
  // The sample grid: the first 4 training examples' reals, and G_ema's images for their labels with fixed z.
  Generator grid(seed_of(cfg), 31);
  const int64_t n = 4;
  grid_z_ = Tensor::randn({n, opt.z_dim}, grid);
  std::vector<int64_t> idx;
  for (int64_t i = 0; i < n; ++i) idx.push_back(i % reals_.size(0));
  grid_real_ = index_rows(reals_, idx).contiguous_copy();
  if (labels_.defined()) grid_c_ = index_rows(labels_, idx).contiguous_copy();
}

std::vector<std::pair<std::string, Optimizer*>> StyleGan2Trainer::optimizers() {
  std::vector<std::pair<std::string, Optimizer*>> out{{"G", adam_G_.get()}};
  for (size_t k = 0; k < critics_.size(); ++k) out.emplace_back(critics_[k].name, adam_D_[k].get());
  return out;
}

Tensor StyleGan2Trainer::draw_z(int64_t n) { return Tensor::randn({n, G_->options.z_dim}, noise_); }

Tensor StyleGan2Trainer::draw_labels(int64_t n) {
  if (!labels_.defined()) return Tensor();
  std::vector<int64_t> idx;
  for (int64_t i = 0; i < n; ++i) idx.push_back(static_cast<int64_t>(noise_.below(labels_.size(0))));
  return index_rows(labels_, idx);
}

std::pair<Tensor, Tensor> StyleGan2Trainer::run_generator(const Tensor& z, const Tensor& c) {
  stylegan2::TextureGenerator& G = *G_;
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

void StyleGan2Trainer::step_network(Module& net, Optimizer& opt, const std::string& name, const Tensor& loss) {
  check_loss(name, loss);
  model_->zero_grad();
  const std::vector<Tensor> params = net.parameters();
  const Tensors g = grad({loss}, params, {}, false, std::nullopt, true);
  for (size_t i = 0; i < params.size(); ++i)
    if (g[i].defined()) Tensor(params[i]).set_grad(g[i]);
  check_gradients(*model_);
  opt.step();
}

train::StepResult StyleGan2Trainer::train_step() {
  const int64_t B = batch_;
  const std::vector<int64_t> idx = sampler_.next(B);
  const Tensor real = index_rows(reals_, idx);
  const Tensor c_real = labels_.defined() ? index_rows(labels_, idx) : Tensor();
  train::StepResult r;

  // Gmain: G fools every critic.
  {
    const Tensor c = draw_labels(B);
    const Tensor img = run_generator(draw_z(B), c).second;
    Tensor loss;
    for (const StyleGan2Critic& k : critics_) {
      const Tensor l = losses::nonsaturating_generator_loss(k.D->forward(view_of(img, k), c));
      loss = loss.defined() ? loss + l : l;
    }
    step_network(*G_, *adam_G_, "G", loss);
    r.losses.emplace_back("G", loss.item());
  }
  // Greg: path length on a smaller batch, gain pl_interval.
  if (pl_weight_ > 0 && step() % pl_interval_ == 0) {
    const int64_t n = std::max<int64_t>(B / pl_shrink_, 1);
    const Tensor c = draw_labels(n);
    const Tensor ws = run_generator(draw_z(n), c).first;
    stylegan2::TextureGenerator& G = *G_;
    const losses::PathLength pl = losses::path_length_penalty(
        [&](const Tensor& w) { return G.synthesize(w, stylegan2::Noise{stylegan2::NoiseMode::random, &noise_}); },
        ws, pl_mean_.item(), pl_decay_, noise_);
    {
      NoGradGuard ng;
      pl_mean_.fill_(pl.mean);
    }
    const Tensor pen = mean(pl.penalty);
    step_network(*G_, *adam_G_, "pl", pen * (pl_weight_ * static_cast<double>(pl_interval_)));
    r.losses.emplace_back("pl", pen.item());
  }
  // Dmain and Dreg of each critic, on one fake batch.
  Tensor fake, c_fake;
  {
    NoGradGuard ng;
    c_fake = draw_labels(B);
    fake = run_generator(draw_z(B), c_fake).second.detach();
  }
  const bool r1_now = r1_gamma_ > 0 && step() % r1_interval_ == 0;
  std::vector<std::pair<std::string, double>> r1_values;
  for (size_t k = 0; k < critics_.size(); ++k) {
    const StyleGan2Critic& critic = critics_[k];
    stylegan2::Discriminator& D = *critic.D;
    const Tensor loss = losses::nonsaturating_discriminator_loss(D.forward(view_of(fake, critic), c_fake),
                                                                 D.forward(view_of(real, critic), c_real));
    step_network(D, *adam_D_[k], critic.name, loss);
    r.losses.emplace_back(critic.name, loss.item());
    if (r1_now) {
      const Tensor pen =
          mean(losses::r1_penalty([&](const Tensor& x) { return D.forward(x, c_real); }, view_of(real, critic)));
      step_network(D, *adam_D_[k], critic.r1_name, pen * (r1_gamma_ / 2 * static_cast<double>(r1_interval_)));
      r1_values.emplace_back(critic.r1_name, pen.item());
    }
  }
  r.losses.insert(r.losses.end(), r1_values.begin(), r1_values.end());
  model_->zero_grad();
  ema_->update(ema_beta_);
  r.images = B;
  return r;
}

std::pair<Tensor, Tensor> StyleGan2Trainer::grid_images() {
  NoGradGuard ng;
  stylegan2::TextureGenerator& G = *ema_holder_->G;
  const Tensor img = G.forward(grid_z_, grid_c_, 1.0, stylegan2::Noise{stylegan2::NoiseMode::constant, nullptr});
  return {clamp((img + 1.0) * 0.5, 0.0, 1.0), clamp((grid_real_ + 1.0) * 0.5, 0.0, 1.0)};
}

Tensor StyleGan2Trainer::grid_of(const std::vector<Tensor>& rows) {
  const int64_t n = rows.at(0).size(0), R = rows[0].size(2);
  const Tensor all = stack(rows, 0);  // [K, n, 3, R, R]
  return reshape(contiguous(permute(all, {2, 0, 3, 1, 4})), {3, static_cast<int64_t>(rows.size()) * R, n * R});
}

}  // namespace hf::stages
