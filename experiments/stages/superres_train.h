// Stage `superres` (paper §3.5; spec §7.2; Real-ESRGAN's finetune_realesrgan_x4plus_pairdata.yml): per step a G
// step on L_G = l1_weight |G(lo) - hi|_1 + perceptual_weight P(G(lo), hi) + gan_weight softplus(-D(G(lo))) (D and
// the VGG19 of BasicSR's perceptual loss P frozen; P only with user-given VGG19 weights), then, with the GAN term, a
// D step on softplus(D(G(lo) detached)) + softplus(-D(hi)) (BasicSR's vanilla GAN loss is this BCE with logits);
// Adam for each (optimisers "G" and "D"); MultiStepLR on steps; after each step the EMA of G (decay ema.decay),
// checkpointed under /ema/parameters/G.*. The pairs are superres_pairs.h's, random crops of `patch` when > 0 and
// Gaussian input noise per batch. Streams: DatasetTrainer's init, data and noise.
#pragma once
#include <memory>

#include "framework/io/config/config.h"
#include "framework/optim/adam.h"
#include "framework/optim/ema.h"
#include "framework/optim/lr_scheduler.h"
#include "framework/train/dataset_trainer.h"
#include "models/superres/superres_model.h"
#include "models/superres/superres_pairs.h"
#include "models/vgg19/perceptual_loss.h"

namespace hf::stages {

class SuperresTrainer : public train::DatasetTrainer {
 public:
  static std::unique_ptr<SuperresTrainer> create(const Config& cfg, train::TrainerOptions options);
  SuperresTrainer(const Config& cfg, train::TrainerOptions options, superres::SuperresPairs pairs,
                  std::shared_ptr<superres::SuperresModel> model, int64_t scale);

  superres::SuperresModel& superres() { return *model_; }
  pix2pix::ImageTranslator& generator_ema() { return *ema_holder_->G; }
  int64_t steps_per_epoch() const { return steps_per_epoch_; }

 protected:
  Module& model() override { return *model_; }
  const Module& model() const override { return *model_; }
  Module* ema_model() override { return ema_holder_.get(); }
  std::vector<std::pair<std::string, Optimizer*>> optimizers() override;
  train::StepResult train_step() override;
  // --init: G's weights (official ones converted by scripts/convert_weights.py, or another superres run), the EMA
  // from the file's EMA G when it has one; D, when the file has it and this run uses it.
  void init_weights(const std::filesystem::path& file, const io::Checkpoint& ck) override;

 private:
  superres::SuperresPairs pairs_;
  int64_t scale_, batch_, steps_per_epoch_, patch_;
  double l1_weight_, gan_weight_, perceptual_weight_, noise_std_, ema_decay_;
  std::unique_ptr<vgg19::PerceptualLoss> perceptual_;  // only when perceptual_weight_ > 0
  std::shared_ptr<superres::SuperresModel> model_;
  std::shared_ptr<superres::SuperresEma> ema_holder_;
  std::unique_ptr<EMA> ema_;
  std::unique_ptr<Adam> adam_g_, adam_d_;
  std::unique_ptr<MultiStepLR> schedule_g_, schedule_d_;
};

}  // namespace hf::stages
