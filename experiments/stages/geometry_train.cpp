// Stage `geometry`: training the part-based VAE F (spec §2.2; Aliari et al. 2023, src/utils/train_eval.py).
#include "experiments/stages/geometry_train.h"
#include "experiments/stages/stage_options.h"

#include <cmath>

#include "experiments/stages/epochs.h"
#include "experiments/stages/geometry_schema.h"
#include "datasets/template/builtin_head.h"
#include "framework/core/error.h"
#include "framework/ops/arith.h"
#include "framework/ops/index.h"
#include "framework/optim/adam_config.h"
#include "framework/train/stage_registry.h"
#include "losses/kl.h"
#include "losses/reconstruction.h"
#include "models/mesh_vae/part_control_loss.h"

namespace hf::stages {

namespace {

std::vector<int64_t> train_subjects(const data::GeometryData& d) {
  std::vector<int64_t> t = d.indices(0);
  HF_CHECK(!t.empty(), "geometry: ", d.file.string(), " has no training subjects (every /split entry is 1)");
  return t;
}

int64_t steps_per_epoch_of(const data::GeometryData& d, int64_t batch) {
  return steps_per_epoch(static_cast<int64_t>(train_subjects(d).size()), batch);
}

// Non-finite vertices would only surface later as a NaN loss; name the subject instead.
void check_finite(const data::GeometryData& d) {
  const Tensor v = d.vertices.contiguous_copy();
  const float* p = v.data<float>();
  const int64_t per = v.size(1) * 3;
  for (int64_t s = 0; s < v.size(0); ++s)
    for (int64_t i = 0; i < per; ++i)
      HF_CHECK(std::isfinite(p[s * per + i]), "geometry: ", d.file.string(), ": dataset '/vertices' of subject ",
               d.ids[static_cast<size_t>(s)], " holds ", p[s * per + i], " at vertex ", i / 3);
}

std::vector<mesh_vae::LabelClasses> label_classes(const data::GeometryData& d) {
  std::vector<mesh_vae::LabelClasses> out;
  for (const auto& l : d.labels) out.push_back({l.name, l.classes});
  return out;
}

}  // namespace

mesh_vae::PartVaeConfig part_vae_config(const Config& cfg) {
  return mesh_vae::part_vae_options().read(cfg.section("model"));
}

std::unique_ptr<GeometryTrainer> GeometryTrainer::create(const Config& cfg, train::TrainerOptions options) {
  const std::filesystem::path file = cfg.get_path("data");
  HF_CHECK(!file.empty(), "geometry: no dataset; give data=FILE.h5 (made by headforge prepare)");
  data::GeometryData d = data::read_geometry_data(file);
  const int64_t epochs = cfg.get_int("train.epochs");
  if (epochs > 0) options.steps = epochs * steps_per_epoch_of(d, cfg.get_int("train.batch"));
  return std::make_unique<GeometryTrainer>(cfg, std::move(options), std::move(d));
}

GeometryTrainer::GeometryTrainer(const Config& cfg, train::TrainerOptions options, data::GeometryData d)
    : DatasetTrainer(std::move(options), seed_of(cfg), static_cast<int64_t>(train_subjects(d).size())),
      data_(std::move(d)),
      train_(train_subjects(data_)),
      batch_(cfg.get_int("train.batch")),
      steps_per_epoch_(steps_per_epoch_of(data_, batch_)),
      lr0_(cfg.get_double("optim.lr")),
      lr_decay_(cfg.get_double("schedule.lr_decay")),
      kl_weight_(cfg.get_double("loss.kl_weight")),
      control0_(cfg.get_double("loss.control_weight")),
      control_growth_(cfg.get_double("loss.control_growth")),
      control_range_(cfg.get_double("loss.control_range")) {
  check_finite(data_);
  train_vertices_ = index_select(
      data_.vertices, 0, Tensor::from_vector<int64_t>(train_, {static_cast<int64_t>(train_.size())}));
  const mesh_vae::PartVaeConfig pc = part_vae_config(cfg);
  const mesh_vae::TemplateHierarchy h =
      mesh_vae::build_template_hierarchy(data_.tmpl, pc.full_factors, pc.part_factors, pc.hierarchy_cache,
                                         mesh_vae::parse_mirror_hierarchy(pc.mirror_hierarchy));
  model_ = std::make_shared<mesh_vae::GeometryGenerator>(data_.tmpl, h, pc, label_classes(data_),
                                                         mesh_vae::class_groups(data_, train_), init_);
  model_->vae().fit_scaler(train_vertices_);
  part_vertices_.assign(data::part_names().size(), {});
  for (size_t v = 0; v < data_.tmpl.vertex_part.size(); ++v)
    part_vertices_[static_cast<size_t>(data_.tmpl.vertex_part[v])].push_back(static_cast<int64_t>(v));
  adam_ = std::make_unique<Adam>(model_->parameters(), adam_options(cfg.section("optim")));
}

double GeometryTrainer::learning_rate_at(int64_t step) const {
  return lr0_ * std::pow(lr_decay_, static_cast<double>(step / steps_per_epoch_));
}

double GeometryTrainer::control_weight_at(int64_t step) const {
  return control0_ * std::pow(control_growth_, static_cast<double>(step / steps_per_epoch_));
}

train::StepResult GeometryTrainer::train_step() {
  mesh_vae::PartVae& vae = model_->vae();
  std::vector<int64_t> idx = sampler_.next(batch_);
  const Tensor x = vae.standardise(
      index_select(train_vertices_, 0, Tensor::from_vector<int64_t>(idx, {static_cast<int64_t>(idx.size())})));
  const mesh_vae::Encoded e = vae.encode(x);
  const Tensor z = mesh_vae::PartVae::reparameterise(e, noise_);
  const Tensor out = vae.decode(z);
  const Tensor rec = losses::l1_loss(out, x);
  const Tensor kl = losses::kl_divergence(e.mu, e.logvar);
  const double c = control_weight_at(step());
  Tensor loss = rec + kl * kl_weight_;
  Tensor ctrl;
  if (c > 0) {
    ctrl = mesh_vae::part_control_loss(vae, z, out, noise_, part_vertices_, control_range_);
    loss = loss + ctrl * c;
  }
  adam_->set_lr(learning_rate_at(step()));
  adam_->zero_grad();
  check_loss("loss", loss);
  loss.backward();
  check_gradients(*model_);
  adam_->step();
  train::StepResult r;
  r.losses = {{"loss", loss.item()}, {"rec", rec.item()}, {"kl", kl.item()}};
  if (ctrl.defined()) r.losses.emplace_back("ctrl", ctrl.item());
  r.images = static_cast<int64_t>(idx.size());
  return r;
}

void GeometryTrainer::before_checkpoint() { model_->update_class_statistics(data_, train_); }

namespace {

// --random-init: F on the built-in template with fresh weights, no labels, the "all" group at N(0, I) and the scaler
// fitted to the template alone (mean the template, std 1 cm: StandardScaler's rule for constant features), so the
// untrained F decodes heads around the template.
train::UntrainedModel untrained_geometry(const Config& cfg) {
  const data::HeadTemplate tmpl = data::builtin_head_template();
  const mesh_vae::PartVaeConfig pc = part_vae_config(cfg);
  const mesh_vae::TemplateHierarchy h =
      mesh_vae::build_template_hierarchy(tmpl, pc.full_factors, pc.part_factors, pc.hierarchy_cache);
  Generator init(seed_of(cfg), 1);  // DatasetTrainer's init stream
  auto model = std::make_shared<mesh_vae::GeometryGenerator>(tmpl, h, pc, std::vector<mesh_vae::LabelClasses>{},
                                                             std::vector<mesh_vae::ClassRequest>(1), init);
  std::vector<float> v;
  for (const auto& p : tmpl.mesh.positions) v.insert(v.end(), p.begin(), p.end());
  model->vae().fit_scaler(Tensor::from_vector<float>(v, {1, tmpl.num_vertices(), 3}));
  return {model, nullptr};
}

// The types the stage's sections take.
void register_components(TypeRegistry& registry) {
  registry.add("model", "part_vae", part_vae_schema(),
               "the part-based mesh VAE of Aliari et al. 2023 (models/mesh_vae/part_vae.h)");
  register_adam(registry);
}

// create() reads the dataset first: train.epochs becomes train.steps.
const train::StageRegistrar kGeometryStage(
    {.name = "geometry",
     .help = "the part-based mesh VAE F (geometry generator) on a prepared dataset's vertices",
     .keys = geometry_schema,
     .register_components = register_components,
     .create = GeometryTrainer::create,
     .untrained = untrained_geometry});

}  // namespace

}  // namespace hf::stages
