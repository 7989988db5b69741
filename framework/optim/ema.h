// Exponential moving average of a module's parameters into a second module of the same architecture
// (StyleGAN2's G_ema): ema = p + (ema - p) * beta per parameter, buffers copied.
#pragma once
#include <cstdint>
#include <memory>

#include "framework/nn/module.h"

namespace hf {

// 0.5^(batch / half_life_images): the beta for which an image's weight halves every half_life_images
// images (StyleGAN2: ema_beta = 0.5 ** (batch_size / (ema_kimg * 1000))).
double beta_from_half_life(int64_t batch, double half_life_images);

class EMA {
 public:
  // `average` must have the same parameter and buffer names and shapes as `source`; it gets source's
  // values, is put in eval mode and stops requiring grad.
  EMA(std::shared_ptr<Module> source, std::shared_ptr<Module> average);

  void update(double beta);  // beta in [0, 1]: 0 copies the source, 1 keeps the average
  const std::shared_ptr<Module>& module() const { return average_; }
  const std::shared_ptr<Module>& source() const { return source_; }

 private:
  std::shared_ptr<Module> source_, average_;
  NamedTensors src_params_, avg_params_, src_buffers_, avg_buffers_;
};

}  // namespace hf
