// The training examples of the four translators (paper §3.3-3.4; spec §4-6; dataset paths as `prepare` writes
// them, docs/datasets.md), in network values (the task's per-channel coding):
//   skin_tone:    (M of subject s, alpha_k as a constant plane) -> A_alpha[s, k], over every training subject and
//                 every /alphas value not held out (a dataset without /alphas is an error saying so);
//   reflectance:  concat(A, H) -> C;   specular: C -> S;
//   displacement: C -> displacement (cm, divided by the training split's largest |displacement|), random
//                 patch x patch crops (the same window of input and target) when `patch` > 0.
// Maps in [0, 1] are coded as 2 v - 1; alpha by alpha.range to [-1, 1].
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/rng.h"
#include "framework/io/config/config.h"
#include "models/pix2pix/translator_model.h"

namespace hf::stages {

struct TranslatorBatch {
  Tensor input, target;  // [B, in, P, P], [B, out, P, P] network values
};

struct TranslatorData {
  pix2pix::TranslatorTask task;
  int64_t num_examples = 0;  // training examples (one epoch)
  // The examples `indices` (in [0, num_examples)); `crops` draws the displacement patches.
  std::function<TranslatorBatch(const std::vector<int64_t>& indices, Generator& crops)> batch;
};

// Reads cfg's `data` file at `res` for `stage`; errors name the file and what is missing.
TranslatorData read_translator_data(const std::string& stage, const Config& cfg);

// --random-init: the task of `stage` without a dataset, the codings read_translator_data makes for it (unit maps to
// [-1, 1], alpha by alpha.range) but the displacement in cm unscaled (no training split to take its largest
// magnitude from) and the texel length of the built-in template's atlas at `res`.
pix2pix::TranslatorTask untrained_translator_task(const std::string& stage, const Config& cfg);

// The constant alpha plane(s): [B, 1, rows, cols] holding each alpha mapped from [lo, hi] to [-1, 1].
Tensor alpha_planes(const std::vector<double>& alphas, double lo, double hi, int64_t rows, int64_t cols);

}  // namespace hf::stages
