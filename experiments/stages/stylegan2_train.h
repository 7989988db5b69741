// What the StyleGAN2 stages share (stage `texture`: G with D_M, D_H, D_MH, paper §3.2; stage `uv_baseline`: G with one
// D, spec §8), so the baseline trains with the same losses and schedule (spec §3.5; stylegan2-ada-pytorch
// training/training_loop.py and training/loss.py StyleGAN2Loss). One step is stylegan2-ada's phases in order: Gmain
// (non-saturating loss summed over the critics, style mixing), Greg (path length, on steps 0, pl_interval, ...), then
// per critic Dmain and Dreg (R1 on reals by double backward, on steps 0, r1_interval, ...), each phase its own Adam
// step with the lazy-regularisation correction; then G_ema. The critics see one fake batch per step, each its own
// slice of G's channels. Random streams (run.seed): "init" (weights, stream 1), "data" (the epoch sampler, stream
// 11), "noise" (z, fake labels, style mixing, per-layer noise, path-length projections, stream 21).
#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framework/io/config/config.h"
#include "framework/optim/adam.h"
#include "framework/optim/ema.h"
#include "framework/train/dataset_trainer.h"
#include "models/stylegan2/discriminator.h"
#include "models/stylegan2/texture_checkpoint.h"

namespace hf::stages {

// One discriminator and the channels of G's output it judges.
struct StyleGan2Critic {
  std::string name;     // its Adam and its loss in stats.jsonl ("D_M")
  std::string r1_name;  // its R1 penalty in stats.jsonl ("r1_M")
  std::shared_ptr<stylegan2::Discriminator> D;
  int64_t first_channel = 0, channels = 0;
};

// The keys after a StyleGAN2 stage's own: optim (adam), loss.*, ema.kimg, train.epochs.
void add_stylegan2_training_keys(Schema& s, const std::string& optim_help);

// Every value of reals [N, C, R, R] finite; otherwise an error naming the stage, the file, where channel c came from
// in it (sources[c]: "/maps/64/M") and the training subject.
void check_finite_reals(const std::string& stage, const std::filesystem::path& file, const Tensor& reals,
                        const std::vector<std::string>& sources);

class StyleGan2Trainer : public train::DatasetTrainer {
 public:
  stylegan2::TextureGenerator& generator_ema() { return *ema_holder_->G; }
  double ema_beta() const { return ema_beta_; }

 protected:
  // reals [N, C, R, R] in G's [-1, 1] scale and labels [N, D] (undefined: unconditioned) of the training examples.
  StyleGan2Trainer(const Config& cfg, train::TrainerOptions options, std::string stage, Tensor reals, Tensor labels);
  // Once the stage has built its model (weights from init_): G, the critics, the loss.pl_mean buffer and the module
  // holding them all (zeroed and checked around every phase). Builds G_ema, the Adams and the sample grid's draws.
  void attach(Module& model, std::shared_ptr<stylegan2::TextureGenerator> G, Tensor pl_mean,
              std::vector<StyleGan2Critic> critics, const Config& cfg);

  Module* ema_model() override { return ema_holder_.get(); }
  std::vector<std::pair<std::string, Optimizer*>> optimizers() override;
  train::StepResult train_step() override;

  // G_ema's images for the grid's fixed z and labels (constant noise) and the matching reals, both mapped to [0, 1]:
  // {fake, real}, [4, C, R, R] each (the first 4 training examples).
  std::pair<Tensor, Tensor> grid_images();
  // Rows of n RGB images ([n, 3, R, R] each) as one [3, rows * R, n * R] picture.
  static Tensor grid_of(const std::vector<Tensor>& rows);

  std::string stage_;
  Tensor reals_, labels_;

 private:
  Tensor draw_z(int64_t n);
  Tensor draw_labels(int64_t n);  // labels of random training examples (undefined when unconditioned)
  // ws with style mixing, then the image with random noise.
  std::pair<Tensor, Tensor> run_generator(const Tensor& z, const Tensor& c);
  // Sets `net`'s gradients to d loss / d its parameters, checks them and steps `opt`.
  void step_network(Module& net, Optimizer& opt, const std::string& name, const Tensor& loss);

  int64_t batch_;
  double r1_gamma_, pl_weight_, pl_decay_, style_mixing_, ema_beta_;
  int64_t r1_interval_, pl_interval_, pl_shrink_;
  Module* model_ = nullptr;
  std::shared_ptr<stylegan2::TextureGenerator> G_;
  Tensor pl_mean_;
  std::vector<StyleGan2Critic> critics_;
  std::shared_ptr<stylegan2::TextureEma> ema_holder_;
  std::unique_ptr<EMA> ema_;
  std::unique_ptr<Adam> adam_G_;
  std::vector<std::unique_ptr<Adam>> adam_D_;
  Tensor grid_z_, grid_c_, grid_real_;  // the sample grid's fixed z, labels and its examples' reals
};

}  // namespace hf::stages
