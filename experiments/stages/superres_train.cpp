// The super-resolution trainer and its stage registration (paper §3.5; spec §7.2; issue 13).
#include "experiments/stages/superres_train.h"
#include "experiments/stages/stage_options.h"

#include "experiments/stages/epochs.h"
#include "experiments/stages/superres_schema.h"
#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/ops/arith.h"
#include "framework/ops/index.h"
#include "framework/ops/shape.h"
#include "framework/optim/adam_config.h"
#include "framework/train/stage_registry.h"
#include "losses/gan.h"
#include "losses/reconstruction.h"

namespace hf::stages {

namespace {

// The stage's `scale` sets model.scale unless the config gives model.scale itself (then they must agree).
superres::GeneratorSpec generator_spec(const Config& cfg, int64_t scale) {
  const std::string type = cfg.type_of("model");
  superres::GeneratorSpec g = superres::GeneratorSpec::read(type, cfg.section("model"));
  const bool explicit_scale = cfg.origin("model.scale").source != "default";
  HF_CHECK(!explicit_scale || g.scale() == scale, "superres: model.scale ", g.scale(), " and scale ", scale,
           " disagree (leave model.scale out: the stage's scale sets it)");
  (type == superres::kSrvggType ? g.srvgg.scale : g.rrdbnet.scale) = scale;
  return g;
}

// G (and D with the GAN term) of `task` as the config builds them, fresh weights from `init`.
std::shared_ptr<superres::SuperresModel> build_superres(const Config& cfg, const superres::SuperresTask& task,
                                                        Generator& init) {
  const int64_t res = task.res, scale = cfg.get_int("scale");
  const bool gan = cfg.get_double("loss.gan_weight") > 0;
  HF_CHECK(task.patch <= res && task.patch % scale == 0, "superres: patch ", task.patch,
           " must be at most res ", res, " and a multiple of scale ", scale);
  HF_CHECK(cfg.get_double("loss.perceptual_weight") <= 0 || task.patch >= 16, "superres: the perceptual term's VGG19 "
           "needs patches (", task.patch, ") of at least 16 (conv5_4 is after four 2x2 max pools)");
  HF_CHECK(!gan || task.patch % 8 == 0, "superres: the GAN term's UNetDiscriminatorSN needs patches (", task.patch,
           ") that are multiples of 8");
  const superres::GeneratorSpec g = generator_spec(cfg, scale);
  std::optional<superres::UnetDiscriminatorOptions> d;
  if (gan) d = superres::unet_discriminator_options().read(cfg.section("discriminator"));
  auto model = std::make_shared<superres::SuperresModel>(task, g, d, init);
  HF_CHECK((task.patch / scale) % model->G().size_multiple() == 0, "superres: input patches ", task.patch / scale,
           " must be multiples of ", model->G().size_multiple(), " at scale ", scale);
  return model;
}

// --random-init: the networks with fresh weights and no data; each map's channels from its name (C and A 3, the
// others 1) and map_scale 1 (no training split to take the displacement's largest magnitude from).
train::UntrainedModel untrained_superres(const Config& cfg) {
  superres::SuperresTask task;
  task.maps = cfg.get_list<std::string>("maps");
  for (const std::string& m : task.maps) {
    const int64_t c = m == "C" || m == "A" ? 3 : 1;
    HF_CHECK(task.channels == 0 || task.channels == c, "superres: maps ", join(task.maps, ", "),
             " differ in channels (one network takes maps of one channel count)");
    task.channels = c;
    task.map_scale.push_back(1.0);
  }
  task.res = cfg.get_int("res");
  task.patch = cfg.get_int("patch") > 0 ? cfg.get_int("patch") : task.res;
  task.blur = cfg.get_double("degradation.blur");
  Generator init(seed_of(cfg), 1);  // DatasetTrainer's init stream
  auto model = build_superres(cfg, task, init);
  Generator unused(0, 0);
  auto ema = std::make_shared<superres::SuperresEma>(model->spec().build(task.channels, task.channels, unused));
  ema->G->load_state_dict(model->G().state_dict());
  return {model, ema};
}

}  // namespace

std::unique_ptr<SuperresTrainer> SuperresTrainer::create(const Config& cfg, train::TrainerOptions options) {
  const bool perceptual = cfg.get_double("loss.perceptual_weight") > 0;
  HF_CHECK(!perceptual || !cfg.get_path("loss.perceptual_vgg19").empty(), "superres: loss.perceptual_weight ",
           cfg.get_double("loss.perceptual_weight"),
           " needs VGG19 weights: give loss.perceptual_vgg19=FILE.h5, made from torchvision's vgg19-dcbb9e9d.pth by "
           "scripts/convert_weights.py --kind vgg19 (or set loss.perceptual_weight=0)");
  const std::filesystem::path file = cfg.get_path("data");
  HF_CHECK(!file.empty(), "superres: no dataset; give data=FILE.h5 (made by headforge prepare)");
  const int64_t res = cfg.get_int("res"), scale = cfg.get_int("scale");
  superres::SuperresPairs pairs = superres::read_superres_pairs(file, cfg.get_list<std::string>("maps"), res, scale,
                                                                cfg.get_double("degradation.blur"), 0);
  const int64_t epochs = cfg.get_int("train.epochs");
  if (epochs > 0) options.steps = epochs * stages::steps_per_epoch(pairs.lo.size(0), cfg.get_int("train.batch"));
  superres::SuperresTask task;
  task.maps = pairs.maps;
  task.map_scale = pairs.map_scale;
  task.channels = pairs.channels;
  task.res = res;
  task.patch = cfg.get_int("patch") > 0 ? cfg.get_int("patch") : res;
  task.blur = pairs.lo_from_dataset ? 0.0 : cfg.get_double("degradation.blur");
  Generator init(seed_of(cfg), 1);
  auto model = build_superres(cfg, task, init);
  auto t = std::make_unique<SuperresTrainer>(cfg, std::move(options), std::move(pairs), std::move(model), scale);
  t->init_ = init;  // the stream as the weights left it
  return t;
}

SuperresTrainer::SuperresTrainer(const Config& cfg, train::TrainerOptions options, superres::SuperresPairs pairs,
                                 std::shared_ptr<superres::SuperresModel> model, int64_t scale)
    : DatasetTrainer(std::move(options), seed_of(cfg), pairs.lo.size(0)),
      pairs_(std::move(pairs)),
      scale_(scale),
      batch_(cfg.get_int("train.batch")),
      steps_per_epoch_(stages::steps_per_epoch(pairs_.lo.size(0), batch_)),
      patch_(model->task().patch),
      l1_weight_(cfg.get_double("loss.l1_weight")),
      gan_weight_(cfg.get_double("loss.gan_weight")),
      perceptual_weight_(cfg.get_double("loss.perceptual_weight")),
      noise_std_(cfg.get_double("degradation.noise")),
      ema_decay_(cfg.get_double("ema.decay")),
      model_(std::move(model)) {
  HF_CHECK(pairs_.lo.size(0) > 0, "superres: no training examples");
  if (perceptual_weight_ > 0)
    perceptual_ = std::make_unique<vgg19::PerceptualLoss>(vgg19::load_vgg19(cfg.get_path("loss.perceptual_vgg19")).net);
  Generator unused(0, 0);  // the EMA copy's initial weights are G's (EMA copies them)
  ema_holder_ = std::make_shared<superres::SuperresEma>(
      model_->spec().build(model_->task().channels, model_->task().channels, unused));
  ema_ = std::make_unique<EMA>(model_->G_ptr(), ema_holder_->G);
  const AdamOptions a = adam_options(cfg.section("optim"));
  const std::vector<int64_t> milestones = cfg.get_list<int64_t>("schedule.milestones");
  const double gamma = cfg.get_double("schedule.gamma");
  adam_g_ = std::make_unique<Adam>(model_->G().parameters(), a);
  schedule_g_ = std::make_unique<MultiStepLR>(*adam_g_, milestones, gamma);
  if (model_->D()) {
    adam_d_ = std::make_unique<Adam>(model_->D()->parameters(), a);
    schedule_d_ = std::make_unique<MultiStepLR>(*adam_d_, milestones, gamma);
  }
}

std::vector<std::pair<std::string, Optimizer*>> SuperresTrainer::optimizers() {
  if (!adam_d_) return {{"G", adam_g_.get()}};
  return {{"G", adam_g_.get()}, {"D", adam_d_.get()}};
}

void SuperresTrainer::init_weights(const std::filesystem::path& file, const io::Checkpoint& ck) {
  auto part = [](const io::ModuleState& s, const std::string& prefix) {
    io::ModuleState out;
    for (const auto& [n, t] : s.parameters)
      if (n.rfind(prefix, 0) == 0) out.parameters.emplace_back(n.substr(prefix.size()), t);
    for (const auto& [n, t] : s.buffers)
      if (n.rfind(prefix, 0) == 0) out.buffers.emplace_back(n.substr(prefix.size()), t);
    return out;
  };
  io::restore_module(file, "G (--init)", part(ck.model, "G."), model_->G());
  const io::ModuleState ema = part(ck.ema, "G.");
  io::restore_module(file, ema.empty() ? "G (--init, as the EMA)" : "ema G (--init)",
                     ema.empty() ? part(ck.model, "G.") : ema, *ema_holder_->G);
  if (model_->D()) {
    const io::ModuleState d = part(ck.model, "D.");
    if (!d.empty()) io::restore_module(file, "D (--init)", d, *model_->D());
  }
}

train::StepResult SuperresTrainer::train_step() {
  pix2pix::ImageTranslator& G = model_->G();
  superres::UnetDiscriminatorSN* D = model_->D();
  const std::vector<int64_t> idx = sampler_.next(batch_);
  const Tensor index = Tensor::from_vector<int64_t>(idx, {static_cast<int64_t>(idx.size())});
  Tensor lo = index_select(pairs_.lo, 0, index), hi = index_select(pairs_.hi, 0, index);
  const int64_t R = hi.size(2);
  if (patch_ < R) {
    // One crop window a batch (Real-ESRGAN's paired_random_crop, per sample there), the same in lo and hi.
    const int64_t p = patch_ / scale_, r = R / scale_;
    const auto y = static_cast<int64_t>(noise_.below(static_cast<uint64_t>(r - p + 1)));
    const auto x = static_cast<int64_t>(noise_.below(static_cast<uint64_t>(r - p + 1)));
    lo = slice(slice(lo, 2, y, y + p), 3, x, x + p).contiguous_copy();
    hi = slice(slice(hi, 2, y * scale_, (y + p) * scale_), 3, x * scale_, (x + p) * scale_).contiguous_copy();
  }
  if (noise_std_ > 0) lo = lo + Tensor::randn(lo.shape(), noise_) * noise_std_;
  const int64_t step_now = step();
  adam_g_->set_lr(schedule_g_->lr_at(step_now));
  if (adam_d_) adam_d_->set_lr(schedule_d_->lr_at(step_now));

  if (D) D->requires_grad_(false);
  const Tensor fake = G.forward(lo, &noise_);
  const Tensor l1 = losses::l1_loss(fake, hi);
  Tensor loss_g = l1 * l1_weight_, gan, percep;
  if (perceptual_) {
    percep = (*perceptual_)(fake, hi);
    loss_g = loss_g + percep * perceptual_weight_;
  }
  if (D) {
    gan = losses::nonsaturating_generator_loss(D->forward(fake));
    loss_g = loss_g + gan * gan_weight_;
  }
  adam_g_->zero_grad();
  check_loss("G", loss_g);
  loss_g.backward();
  check_gradients(G);
  adam_g_->step();
  ema_->update(ema_decay_);

  train::StepResult r;
  r.losses = {{"G", loss_g.item()}, {"G_l1", l1.item()}};
  if (perceptual_) r.losses.emplace_back("G_percep", percep.item());
  if (D) {
    D->requires_grad_(true);
    const Tensor loss_d = losses::nonsaturating_discriminator_loss(D->forward(fake.detach()), D->forward(hi));
    adam_d_->zero_grad();
    check_loss("D", loss_d);
    loss_d.backward();
    check_gradients(*D);
    adam_d_->step();
    r.losses.emplace_back("G_gan", gan.item());
    r.losses.emplace_back("D", loss_d.item());
  }
  r.images = static_cast<int64_t>(idx.size());
  return r;
}

namespace {

void register_components(TypeRegistry& registry) {
  registry.add("model", superres::kRrdbnetType, rrdbnet_schema(),
               "Real-ESRGAN's RRDBNet (models/superres/rrdbnet.h)");
  registry.add("model", superres::kSrvggType, srvgg_schema(),
               "Real-ESRGAN's compact SRVGGNetCompact (models/superres/srvgg.h)");
  registry.add("discriminator", "unet_sn", unet_sn_schema(),
               "Real-ESRGAN's UNetDiscriminatorSN (models/superres/unet_discriminator.h)");
  register_adam(registry);
}

const train::StageRegistrar kSuperres({.name = "superres",
                                       .help = "Real-ESRGAN super-resolution (RRDBNet or SRVGGNetCompact) fine-tuned "
                                               "on the dataset's maps: 256 -> 1024 -> 4096",
                                       .keys = superres_schema,
                                       .register_components = register_components,
                                       .create = [](const Config& cfg, train::TrainerOptions o)
                                           -> std::unique_ptr<train::Trainer> {
                                         return SuperresTrainer::create(cfg, std::move(o));
                                       },
                                       .untrained = untrained_superres});

}  // namespace

}  // namespace hf::stages
