// Stage `geometry`'s training (paper §3.1; Aliari et al. 2023, src/train.py and src/utils/train_eval.py; spec §2.2):
// the part-based VAE on the training split of a prepared dataset (`data=FILE.h5`), loss
// L1_rec + beta KL + C L_ctrl on standardised vertices, Adam with the learning rate x lr_decay per epoch and C x
// control_growth per epoch (both functions of the step, so resumption reproduces them). The per-class latent
// statistics are refreshed before every checkpoint. Random streams (run.seed): "init" (weights, stream 1), "data"
// (the epoch sampler, stream 11), "noise" (reparameterisation and the part-control draws, stream 21).
#pragma once
#include <memory>

#include "datasets/dataset/head_dataset.h"
#include "framework/io/config/config.h"
#include "framework/optim/adam.h"
#include "framework/train/dataset_trainer.h"
#include "models/mesh_vae/geometry_generator.h"

namespace hf::stages {

// The resolved PartVaeConfig of a `model: {type: part_vae}` section.
mesh_vae::PartVaeConfig part_vae_config(const Config& cfg);

class GeometryTrainer : public train::DatasetTrainer {
 public:
  // Reads cfg's `data` file and builds the trainer; with train.epochs > 0 the run's steps become
  // epochs x steps_per_epoch.
  static std::unique_ptr<GeometryTrainer> create(const Config& cfg, train::TrainerOptions options);
  GeometryTrainer(const Config& cfg, train::TrainerOptions options, data::GeometryData data);

  mesh_vae::GeometryGenerator& geometry() { return *model_; }
  const data::GeometryData& data() const { return data_; }
  int64_t steps_per_epoch() const { return steps_per_epoch_; }
  // The schedules at a step: lr0 x lr_decay^epoch and C0 x control_growth^epoch, epoch = step / steps_per_epoch.
  double learning_rate_at(int64_t step) const;
  double control_weight_at(int64_t step) const;

 protected:
  Module& model() override { return *model_; }
  const Module& model() const override { return *model_; }
  std::vector<std::pair<std::string, Optimizer*>> optimizers() override { return {{"adam", adam_.get()}}; }
  train::StepResult train_step() override;
  void before_checkpoint() override;

 private:
  data::GeometryData data_;
  std::vector<int64_t> train_;
  Tensor train_vertices_;  // [N_train, V, 3] cm
  int64_t batch_, steps_per_epoch_;
  double lr0_, lr_decay_, kl_weight_, control0_, control_growth_, control_range_;
  std::vector<std::vector<int64_t>> part_vertices_;  // by the template's part labels
  std::shared_ptr<mesh_vae::GeometryGenerator> model_;
  std::unique_ptr<Adam> adam_;
};

}  // namespace hf::stages
