// Table 3's lip-hue protocol (paper §4.3; spec §9.3): heads generated with the pipeline at two skin tones α_src and
// α_tgt give C_src and C_tgt; the HSV baseline (hsv_baseline.h) takes C_src to C_tgt's mean skin colour, giving
// C_hsv. Each of C_tgt (ours) and C_hsv is compared with its 5 closest training textures by ITA distance
// (|ITA_a − ITA_b|, ITA over the skin mask): the hue error of a pair is the circular hue distance
// min(|h₁ − h₂|, 1 − |h₁ − h₂|), h in [0, 1], averaged over the lips mask's texels. Reported: the mean and the
// population std over every (head, neighbour) pair, for ours and for HSV. Head i draws z_g then z_t from stream
// (seed, i), as `generate --pipeline --seed S --count N` does, so head i is that command's head i.
#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

#include "datasets/skin/colour.h"
#include "models/pipeline/head_pipeline.h"

namespace hf::eval {

inline constexpr int64_t kLipHueNeighbours = 5;

// Mean circular hue distance between two sRGB maps [3, R, R] over mask [R, R] (nonzero inside).
double lip_hue_error(const Tensor& a_srgb, const Tensor& b_srgb, const Tensor& mask);

// The k entries of `candidates` closest to `ita` (ties: the lower index first), at most candidates.size().
std::vector<int64_t> nearest_by_ita(double ita, const std::vector<double>& candidates, int64_t k);

struct LipHueOptions {
  int64_t heads = 100;
  double alpha_src = 1.0, alpha_tgt = 2.0;
  uint64_t seed = 0;
};

struct LipHueSide {
  double mean = 0, std = 0;
  std::vector<double> errors;  // [heads * neighbours], head-major
};

struct LipHueResult {
  LipHueSide ours, hsv;
  int64_t res = 0, training_subjects = 0, lip_texels = 0, skin_texels = 0;
  bool synthetic = false;  // the dataset's /@synthetic
  double mean_fit_residual_lab = 0;  // the HSV fits' ΔE*ab left to C_tgt's mean skin colour, mean over heads
  double mean_source_target_lab = 0;  // ΔE*ab between C_src's and C_tgt's mean skin colour, mean over heads
};

// Runs the protocol. The dataset's C, skin and lips masks are read at the resolution of the pipeline's C (an error
// listing the file's resolutions when it has none there); hf::Error when the training split or a mask is empty.
LipHueResult run_lip_hue(const pipeline::HeadPipeline& pipe, const std::filesystem::path& data,
                         const LipHueOptions& options);

}  // namespace hf::eval
