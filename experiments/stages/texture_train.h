// Stage `texture`'s training (paper §3.2; spec §3.5): G and the three z_g-conditioned discriminators on the training
// split's M and H maps (`data=FILE.h5`, /maps/<res>/, scaled to [-1, 1]); the real subjects' z_g are the encoder means
// of the geometry model F (`geometry=CKPT`), fake labels the z_g of random training subjects. D_M judges M, D_H H and
// D_MH both; the step, its phases and random streams are the StyleGAN2 stages' shared ones (stylegan2_train.h).
#pragma once
#include <memory>

#include "datasets/dataset/map_data.h"
#include "experiments/stages/stylegan2_train.h"
#include "framework/io/config/config.h"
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

class TextureTrainer : public StyleGan2Trainer {
 public:
  static std::unique_ptr<TextureTrainer> create(const Config& cfg, train::TrainerOptions options);
  TextureTrainer(const Config& cfg, train::TrainerOptions options, TextureData data);

  stylegan2::TextureGan& gan() { return *model_; }
  const TextureData& data() const { return data_; }

 protected:
  Module& model() override { return *model_; }
  const Module& model() const override { return *model_; }
  Tensor sample_grid() override;

 private:
  TextureData data_;
  std::shared_ptr<stylegan2::TextureGan> model_;
};

}  // namespace hf::stages
