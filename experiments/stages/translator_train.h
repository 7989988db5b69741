// The translator trainer every translator stage reuses (paper §3.3-3.4: "adversarial + L2"; SPADE's pix2pix_model.py
// and trainers/pix2pix_trainer.py; spec §4.3-4.4, §10.13-10.15), generic over the generator (any
// pix2pix::ImageTranslator; the U-Net here, RRDBNet for super-resolution): per step, a G step on
//   L_G = L_GAN(D(x, G(x))) + feat_weight L_FM + l2_weight mean (G(x) - y)^2
// with D frozen, then a D step on L_D = L_real(D(x, y)) + L_fake(D(x, G(x) detached)), fakes and reals through D in
// one batch; Adam for each (optimisers "G" and "D"); StepLR(step_epochs, gamma) on both, a function of the epoch
// (step / steps per epoch), so resumption reproduces it. Random streams (run.seed): "init" (weights, stream 1),
// "data" (the epoch sampler, 11), "noise" (dropout and training crops, 21).
#pragma once
#include <memory>

#include "experiments/stages/translator_data.h"
#include "framework/io/config/config.h"
#include "framework/optim/adam.h"
#include "framework/optim/lr_scheduler.h"
#include "framework/train/dataset_trainer.h"
#include "losses/multiscale_gan.h"
#include "models/pix2pix/translator_model.h"

namespace hf::stages {

class TranslatorTrainer : public train::DatasetTrainer {
 public:
  // Reads cfg's `data` for `stage` and builds the U-Net translator; with train.epochs > 0 the run's steps become
  // epochs x steps_per_epoch.
  static std::unique_ptr<TranslatorTrainer> create(const std::string& stage, const Config& cfg,
                                                   train::TrainerOptions options);
  // Any generator: `model` holds G and D (TranslatorModel); the trainer does not care which G it is.
  TranslatorTrainer(const Config& cfg, train::TrainerOptions options, TranslatorData data,
                    std::shared_ptr<pix2pix::TranslatorModel> model);

  pix2pix::TranslatorModel& translator() { return *model_; }
  const TranslatorData& data() const { return data_; }
  int64_t steps_per_epoch() const { return steps_per_epoch_; }
  // lr0 x gamma^floor(epoch / step_epochs), epoch = step / steps_per_epoch.
  double learning_rate_at(int64_t step) const;

 protected:
  Module& model() override { return *model_; }
  const Module& model() const override { return *model_; }
  std::vector<std::pair<std::string, Optimizer*>> optimizers() override {
    return {{"G", adam_g_.get()}, {"D", adam_d_.get()}};
  }
  train::StepResult train_step() override;

 private:
  TranslatorData data_;
  int64_t batch_, steps_per_epoch_;
  double lr0_, l2_weight_, feat_weight_;
  losses::GanMode gan_mode_;
  std::shared_ptr<pix2pix::TranslatorModel> model_;
  std::unique_ptr<Adam> adam_g_, adam_d_;
  std::unique_ptr<StepLR> schedule_g_, schedule_d_;  // after the optimisers they refer to
};

}  // namespace hf::stages
