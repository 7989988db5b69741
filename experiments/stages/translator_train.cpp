// The translator trainer and the registration of the four translator stages (paper §3.3-3.4; spec §4-6; issue 12).
#include "experiments/stages/translator_train.h"
#include "experiments/stages/stage_options.h"

#include "experiments/stages/epochs.h"

#include "experiments/stages/translator_schema.h"
#include "framework/core/error.h"
#include "framework/ops/arith.h"
#include "framework/ops/concat.h"
#include "framework/ops/shape.h"
#include "framework/optim/adam_config.h"
#include "framework/train/stage_registry.h"
#include "losses/feature_matching.h"
#include "losses/reconstruction.h"

namespace hf::stages {

namespace {

int64_t steps_per_epoch_of(const TranslatorData& d, int64_t batch) { return steps_per_epoch(d.num_examples, batch); }

// Each scale's outputs split along the batch: the first `n` samples, then the rest.
std::pair<pix2pix::DiscriminatorOutputs, pix2pix::DiscriminatorOutputs> split_batch(
    const pix2pix::DiscriminatorOutputs& out, int64_t n) {
  pix2pix::DiscriminatorOutputs a, b;
  for (const auto& scale : out) {
    a.emplace_back();
    b.emplace_back();
    for (const Tensor& f : scale) {
      a.back().push_back(slice(f, 0, 0, n));
      b.back().push_back(slice(f, 0, n, f.size(0)));
    }
  }
  return {a, b};
}

std::vector<Tensor> logits_of(const pix2pix::DiscriminatorOutputs& out) {
  std::vector<Tensor> l;
  for (const auto& scale : out) l.push_back(scale.back());
  return l;
}

// The U-Net translator of `task` with the config's G and D: fresh weights from `init`.
std::shared_ptr<pix2pix::TranslatorModel> build_translator(const std::string& stage, const pix2pix::TranslatorTask& task,
                                                           const Config& cfg, Generator& init) {
  const pix2pix::UnetOptions g = pix2pix::unet_options().read(cfg.section("model"));
  const pix2pix::PatchDiscriminatorOptions dopt = pix2pix::patch_discriminator_options().read(cfg.section("discriminator"));
  const int64_t m = int64_t{1} << g.depth;
  HF_CHECK(task.patch % m == 0, stage, ": the training maps (", task.patch, "^2) must be a multiple of 2^depth = ", m,
           " (model.depth ", g.depth, ")");
  return pix2pix::TranslatorModel::unet(task, g, dopt, init);
}

}  // namespace

std::unique_ptr<TranslatorTrainer> TranslatorTrainer::create(const std::string& stage, const Config& cfg,
                                                              train::TrainerOptions options) {
  TranslatorData d = read_translator_data(stage, cfg);
  const int64_t epochs = cfg.get_int("train.epochs");
  if (epochs > 0) options.steps = epochs * steps_per_epoch_of(d, cfg.get_int("train.batch"));
  Generator init(seed_of(cfg), 1);
  auto model = build_translator(stage, d.task, cfg, init);
  auto t = std::make_unique<TranslatorTrainer>(cfg, std::move(options), std::move(d), std::move(model));
  t->init_ = init;  // the stream as the weights left it
  return t;
}

TranslatorTrainer::TranslatorTrainer(const Config& cfg, train::TrainerOptions options, TranslatorData d,
                                     std::shared_ptr<pix2pix::TranslatorModel> model)
    : DatasetTrainer(std::move(options), seed_of(cfg), d.num_examples),
      data_(std::move(d)),
      batch_(cfg.get_int("train.batch")),
      steps_per_epoch_(steps_per_epoch_of(data_, batch_)),
      lr0_(cfg.get_double("optim.lr")),
      l2_weight_(cfg.get_double("loss.l2_weight")),
      feat_weight_(cfg.get_double("loss.feat_weight")),
      gan_mode_(losses::parse_gan_mode(cfg.get_string("loss.gan_mode"))),
      model_(std::move(model)) {
  HF_CHECK(data_.num_examples > 0, data_.task.stage, ": no training examples");
  const AdamOptions a = adam_options(cfg.section("optim"));
  adam_g_ = std::make_unique<Adam>(model_->G().parameters(), a);
  adam_d_ = std::make_unique<Adam>(model_->D().parameters(), a);
  const int64_t step_epochs = cfg.get_int("schedule.step_epochs");
  const double gamma = cfg.get_double("schedule.gamma");
  schedule_g_ = std::make_unique<StepLR>(*adam_g_, step_epochs, gamma);
  schedule_d_ = std::make_unique<StepLR>(*adam_d_, step_epochs, gamma);
}

double TranslatorTrainer::learning_rate_at(int64_t step) const {
  return schedule_g_->lr_at(step / steps_per_epoch_);
}

train::StepResult TranslatorTrainer::train_step() {
  pix2pix::ImageTranslator& G = model_->G();
  pix2pix::MultiscaleDiscriminator& D = model_->D();
  const std::vector<int64_t> idx = sampler_.next(batch_);
  const TranslatorBatch b = data_.batch(idx, noise_);
  const auto n = static_cast<int64_t>(idx.size());
  const int64_t epoch_now = step() / steps_per_epoch_;
  adam_g_->set_lr(schedule_g_->lr_at(epoch_now));
  adam_d_->set_lr(schedule_d_->lr_at(epoch_now));

  // G step, D frozen: fakes then reals through D in one batch.
  D.requires_grad_(false);
  const Tensor fake = G.forward(b.input, &noise_);
  const auto [d_fake, d_real] =
      split_batch(D.forward(concat({concat({b.input, fake}, 1), concat({b.input, b.target}, 1)}, 0)), n);
  const Tensor gan = losses::g_loss(logits_of(d_fake), gan_mode_);
  const Tensor fm = losses::feature_matching_loss(d_fake, d_real);
  const Tensor l2 = losses::l2_loss(fake, b.target);
  const Tensor loss_g = gan + fm * feat_weight_ + l2 * l2_weight_;
  adam_g_->zero_grad();
  check_loss("G", loss_g);
  loss_g.backward();
  check_gradients(G);
  adam_g_->step();
  D.requires_grad_(true);

  // D step on the same fakes, detached.
  const auto [f2, r2] = split_batch(
      D.forward(concat({concat({b.input, fake.detach()}, 1), concat({b.input, b.target}, 1)}, 0)), n);
  const Tensor d_fake_loss = losses::d_fake_loss(logits_of(f2), gan_mode_);
  const Tensor d_real_loss = losses::d_real_loss(logits_of(r2), gan_mode_);
  const Tensor loss_d = d_fake_loss + d_real_loss;
  adam_d_->zero_grad();
  check_loss("D", loss_d);
  loss_d.backward();
  check_gradients(D);
  adam_d_->step();

  train::StepResult r;
  r.losses = {{"G", loss_g.item()},  {"G_gan", gan.item()},        {"G_feat", fm.item()},
              {"G_l2", l2.item()},   {"D_fake", d_fake_loss.item()}, {"D_real", d_real_loss.item()}};
  r.images = n;
  return r;
}

namespace {

void register_components(TypeRegistry& registry) {
  registry.add("model", "unet", unet_schema(), "pix2pix's U-Net generator (models/pix2pix/unet.h)");
  registry.add("discriminator", "multiscale_patch", multiscale_patch_schema(),
               "SPADE's multi-scale PatchGAN discriminator (models/pix2pix/patch_discriminator.h)");
  register_adam(registry);
}

train::Stage translator_stage(const std::string& name, const std::string& help) {
  return {.name = name,
          .help = help,
          .keys = [name] { return translator_schema(name); },
          .register_components = register_components,
          .create = [name](const Config& cfg, train::TrainerOptions o) -> std::unique_ptr<train::Trainer> {
            return TranslatorTrainer::create(name, cfg, std::move(o));
          },
          .untrained = [name](const Config& cfg) -> train::UntrainedModel {
            Generator init(seed_of(cfg), 1);  // DatasetTrainer's init stream
            return {build_translator(name, untrained_translator_task(name, cfg), cfg, init), nullptr};
          }};
}

const train::StageRegistrar kSkinTone(translator_stage(
    "skin_tone", "G_A: skin tone A from the melanin/hemoglobin map M and alpha (pix2pix U-Net + SPADE D)"));
const train::StageRegistrar kReflectance(
    translator_stage("reflectance", "G_C: reflectance C from skin tone A and high frequencies H (pix2pix)"));
const train::StageRegistrar kSpecular(translator_stage("specular", "G_Es: specular S from reflectance C (pix2pix)"));
const train::StageRegistrar kDisplacement(translator_stage(
    "displacement", "G_En: displacement from reflectance C on random patches (pix2pix); normals by FFT"));

}  // namespace

}  // namespace hf::stages
