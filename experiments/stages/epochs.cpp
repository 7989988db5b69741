// train.epochs, shared by the dataset stages (issues 6, 11 and 12).
#include "experiments/stages/epochs.h"

namespace hf::stages {

KeySpec train_epochs_key() {
  return KeySpec::integer("train.epochs", 0,
                          "epochs (> 0: train.steps becomes epochs x ceil(training examples / batch); 0: use "
                          "train.steps)")
      .at_least(0);
}

int64_t steps_per_epoch(int64_t examples, int64_t batch) { return (examples + batch - 1) / batch; }

}  // namespace hf::stages
