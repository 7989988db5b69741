// Stage `texture`'s training (paper §3.2; spec §3.5; stylegan2-ada-pytorch training/training_loop.py and
// training/loss.py StyleGAN2Loss): G and the three z_g-conditioned discriminators on the training split's M and H
// maps (`data=FILE.h5`, /maps/<res>/, scaled to [-1, 1]); the real subjects' z_g are the encoder means of the
// geometry model F (`geometry=CKPT`), fake labels the z_g of random training subjects. One step is stylegan2-ada's
// phases in order: Gmain (non-saturating loss summed over D_M, D_H, D_MH, style mixing), Greg (path length, on
// steps 0, pl_interval, ...), then per D Dmain and Dreg (R1 on reals by double backward, on steps 0,
// r1_interval, ...), each phase its own Adam step with the lazy-regularisation correction; then G_ema. The three
// Ds see one fake batch per step. Random streams (run.seed): "init" (weights, stream 1), "data" (the epoch sampler,
// stream 11), "noise" (z_t, fake labels, style mixing, per-layer noise, path-length projections, stream 21).
#pragma once
#include <memory>

#include "datasets/dataset/map_data.h"
#include "framework/io/config/config.h"
#include "framework/optim/adam.h"
#include "framework/optim/ema.h"
#include "framework/train/dataset_trainer.h"
#include "models/stylegan2/texture_checkpoint.h"

namespace hf::stages {

// What the stage conditions on: the training subjects' maps and z_g (undefined when unconditioned).
struct TextureData {
  data::MapData maps;
  std::vector<int64_t> train;  // training subjects (dataset indices)
  Tensor reals;                // [N_train, 4, R, R]: M then H, scaled to [-1, 1]
  Tensor z_g;                  // [N_train, D]: F's encoder means; undefined with conditioning none
  std::string geometry_params_sha256;
};

// Reads the maps and, when conditioned, encodes the subjects with the geometry model: errors name the dataset,
// the checkpoint and both template hashes when they differ.
TextureData read_texture_data(const Config& cfg);

class TextureTrainer : public train::DatasetTrainer {
 public:
  static std::unique_ptr<TextureTrainer> create(const Config& cfg, train::TrainerOptions options);
  TextureTrainer(const Config& cfg, train::TrainerOptions options, TextureData data);

  stylegan2::TextureGan& gan() { return *model_; }
  stylegan2::TextureGenerator& generator_ema() { return *ema_holder_->G; }
  const TextureData& data() const { return data_; }
  double ema_beta() const { return ema_beta_; }

 protected:
  Module& model() override { return *model_; }
  const Module& model() const override { return *model_; }
  Module* ema_model() override { return ema_holder_.get(); }
  std::vector<std::pair<std::string, Optimizer*>> optimizers() override;
  train::StepResult train_step() override;
  Tensor sample_grid() override;

 private:
  Tensor draw_z(int64_t n);
  Tensor draw_labels(int64_t n);  // z_g of random training subjects (undefined when unconditioned)
  // ws with style mixing, then the image with random noise.
  std::pair<Tensor, Tensor> run_generator(const Tensor& z, const Tensor& c);
  // Sets `net`'s gradients to d loss / d its parameters, checks them and steps `opt`.
  void step_network(Module& net, Optimizer& opt, const std::string& name, const Tensor& loss);

  TextureData data_;
  int64_t batch_;
  double r1_gamma_, pl_weight_, pl_decay_, style_mixing_, ema_beta_;
  int64_t r1_interval_, pl_interval_, pl_shrink_;
  std::shared_ptr<stylegan2::TextureGan> model_;
  std::shared_ptr<stylegan2::TextureEma> ema_holder_;
  std::unique_ptr<EMA> ema_;
  std::unique_ptr<Adam> adam_G_, adam_D_M_, adam_D_H_, adam_D_MH_;
  Tensor grid_z_, grid_c_, grid_real_;  // the sample grid's fixed z_t, z_g and its subjects' real maps
};

}  // namespace hf::stages
