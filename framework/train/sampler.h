// Minibatch indices over a fixed set of n items: a fresh seeded permutation every epoch, batches taken in
// order and running on into the next epoch. Its cursor (state()) and its generator go in checkpoints,
// so a resumed run draws exactly the batches the uninterrupted run would have.
#pragma once
#include <cstdint>
#include <vector>

#include "framework/core/rng.h"
#include "framework/optim/optimizer.h"

namespace hf::train {

class EpochSampler {
 public:
  EpochSampler(int64_t n, uint64_t seed, uint64_t stream = 11);

  std::vector<int64_t> next(int64_t batch);  // batch >= 1 indices in [0, n)
  int64_t epoch() const { return epoch_; }
  int64_t size() const { return n_; }
  Generator& generator() { return gen_; }

  // Tensor "order" (int64[n], the current epoch's permutation), counters "epoch", "position" and "size".
  SavedState state() const;
  // hf::Error naming the entry when the state does not fit this sampler (another n, a bad permutation).
  void load_state(const SavedState& s);

 private:
  void shuffle();
  int64_t n_;
  Generator gen_;
  std::vector<int64_t> order_;
  int64_t position_ = 0, epoch_ = 0;
};

}  // namespace hf::train
