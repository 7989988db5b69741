// Stage `uv_baseline`'s training (paper §4, Table 1 "Baseline"; spec §8): G and one unconditional discriminator D on
// the training split's 6-channel UV maps — reflectance C (`/maps/<res>/C`, sRGB-encoded) and the position map of
// the subject's vertices (`/vertices`, rasterised by the template's atlas, normalised by the training split's mean
// and scale), both scaled to [-1, 1]. The step, its phases and random streams are the StyleGAN2 stages' shared ones
// (stylegan2_train.h), so the baseline trains with the texture stage's losses and schedule.
#pragma once
#include <memory>

#include "datasets/template/head_template.h"
#include "experiments/stages/stylegan2_train.h"
#include "framework/io/config/config.h"
#include "models/uv_baseline/uv_baseline_gan.h"

namespace hf::stages {

struct UvBaselineData {
  std::vector<int64_t> train;  // training subjects (dataset indices)
  Tensor reals;                // [N_train, 6, R, R]: C then the position map, in [-1, 1]
  uv_baseline::PositionEncoding encoding;
  data::HeadTemplate tmpl;
};

// Errors name the dataset: no C at res (listing the resolutions it has), no training subjects, a non-finite value.
UvBaselineData read_uv_baseline_data(const Config& cfg);

class UvBaselineTrainer : public StyleGan2Trainer {
 public:
  static std::unique_ptr<UvBaselineTrainer> create(const Config& cfg, train::TrainerOptions options);
  UvBaselineTrainer(const Config& cfg, train::TrainerOptions options, UvBaselineData data);

  uv_baseline::UvBaselineGan& gan() { return *model_; }
  const UvBaselineData& data() const { return data_; }

 protected:
  Module& model() override { return *model_; }
  const Module& model() const override { return *model_; }
  Tensor sample_grid() override;

 private:
  UvBaselineData data_;
  std::shared_ptr<uv_baseline::UvBaselineGan> model_;
};

}  // namespace hf::stages
