// A Trainer over a fixed set of training examples (the dataset stages: geometry, texture, the translators): the
// three random streams each keeps in its checkpoint (init: the weights; data: the epoch order; noise: whatever a
// step draws), the epoch sampler, and their saving and restoring, written once.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/rng.h"
#include "framework/train/sampler.h"
#include "framework/train/trainer.h"

namespace hf::train {

class DatasetTrainer : public Trainer {
 protected:
  // Streams (seed, 1) for the weights, (seed, 11) for the epoch order and (seed, 21) for the steps' draws.
  DatasetTrainer(TrainerOptions options, uint64_t seed, int64_t examples)
      : Trainer(std::move(options)), init_(seed, 1), sampler_(examples, seed, 11), noise_(seed, 21) {}

  std::vector<std::pair<std::string, Generator*>> generators() override {
    return {{"init", &init_}, {"data", &sampler_.generator()}, {"noise", &noise_}};
  }
  SavedState data_cursor() const override { return sampler_.state(); }
  void restore_data_cursor(const SavedState& s) override { sampler_.load_state(s); }
  int64_t epoch() const override { return sampler_.epoch(); }

  Generator init_;
  EpochSampler sampler_;
  Generator noise_;
};

}  // namespace hf::train
