// Figures of the translators (paper §3.3; issue 12; docs/results.md): G_A's skin-tone error against the synthetic
// ground truth for each alpha (the held-out ones show interpolation), and the effect of an edit of H on G_C's C
// (inside the edit, and elsewhere). Both in CIEDE2000 over the skin mask, on sRGB-encoded maps clamped to [0, 1].
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "datasets/dataset/map_data.h"
#include "models/pix2pix/translator_model.h"

namespace hf::eval {

struct SkinToneError {
  struct PerAlpha {
    double alpha = 0;
    bool trained = false;  // false: held out of training (alpha.held_out)
    double mean_de = 0;    // over the subjects' skin texels
    double p95_de = 0;
    double change_de = -1;  // the truth's own change: dE of A_alpha[alpha] against A_alpha[1] (-1: no alpha 1)
  };
  std::vector<PerAlpha> alphas;
  int64_t subjects = 0;
  int64_t texels = 0;  // per subject
};

// G_A on (M of each subject of `subjects`, alpha_k) against /maps/<R>/A_alpha[s, k], for every /alphas value;
// `held_out` marks the alphas left out of training. d holds M and A_alpha at G_A's resolution.
SkinToneError skin_tone_error(const pix2pix::TranslatorModel& ga, const data::MapData& d,
                              const std::vector<int64_t>& subjects, const std::vector<double>& held_out);

// The tone as alpha slides (the paper's skin-tone control must change it smoothly and monotonically): the mean L*
// over the subjects' skin texels of G_A(M, alpha) at `steps` + 1 alphas evenly from the smallest to the largest of
// /alphas, beside the ground truth's mean L* at the dataset's own alphas.
struct ToneSweep {
  struct Point {
    double alpha = 0;
    double lightness = 0;  // mean L* of G_A's output
  };
  std::vector<Point> points;
  std::vector<Point> truth;  // the dataset's A_alpha at /alphas
  bool monotone = false;     // every step of L* has the sign of the overall change (or is zero)
  int64_t reversals = 0;     // steps against that sign
  double largest_step = 0;   // the largest |change of L*| between neighbouring alphas
  double smallest_step = 0;  // the smallest
};

ToneSweep tone_sweep(const pix2pix::TranslatorModel& ga, const data::MapData& d, const std::vector<int64_t>& subjects,
                     int64_t steps);

struct EditEffect {
  int64_t inside = 0, outside = 0;      // texels (skin mask) within `margin` of an edited H texel, and the rest
  double inside_mean = 0, inside_max = 0;
  double outside_mean = 0, outside_p99 = 0, outside_max = 0;
  double outside_below_1 = 0;  // share of the outside texels with dE < 1
};

// C = G_C(A, H) against G_C(A, H_edit), [3, R, R] / [1, R, R] map values.
EditEffect edit_effect(const pix2pix::TranslatorModel& gc, const Tensor& A, const Tensor& H, const Tensor& H_edit,
                       const Tensor& skin_mask, int64_t margin);

// The built-in edit of the figure: H set to 0 inside the mask `erase` (a beard removed) and `wrinkles` horizontal
// lines of H = 1, two texels apart, above the brows mask across its width (forehead wrinkles drawn). [1, R, R].
Tensor edited_high_frequency(const Tensor& H, const data::MapData& d, const std::string& erase, int64_t wrinkles);

}  // namespace hf::eval
