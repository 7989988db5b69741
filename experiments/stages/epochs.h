// The `train.epochs` key the dataset stages share (geometry, texture, the translators): > 0 sets train.steps to epochs x steps per
// epoch, 0 keeps train.steps, so `train.epochs=0 train.steps=N` gives a short run of any config.
#pragma once
#include <cstdint>

#include "framework/io/config/config.h"

namespace hf::stages {

KeySpec train_epochs_key();

// ceil(examples / batch): training subjects, or (skin_tone) subject and alpha pairs.
int64_t steps_per_epoch(int64_t examples, int64_t batch);

}  // namespace hf::stages
