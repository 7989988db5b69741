// Does texture follow geometry? (paper §3.2 and its beard example; issue 11 "Figures"): the group gap — mean
// melanin (M channel 0) over the skin mask of heads of class B minus class A (default ethnicity g6 minus g1) — and
// the beard gap — melanin inside the beard mask minus the rest of the skin, class B minus class A heads (default
// male minus female) — on a dataset's own M maps, and on heads made by the texture generator G_ema from the geometry
// model F's class samples (z_g ~ F's class statistics, z_t ~ N(0, I)). An unconditioned G cannot tie either gap to
// z_g: its two classes differ only by noise.
#pragma once
#include <cstdint>
#include <string>
#include <utility>

#include "datasets/dataset/head_dataset.h"
#include "datasets/dataset/map_data.h"
#include "models/mesh_vae/geometry_generator.h"
#include "models/stylegan2/texture_generator.h"

namespace hf::eval {

using ClassPair = std::pair<std::string, std::string>;  // label, value (ethnicity, g1)

struct Gap {
  double a = 0, b = 0;  // the per-head figure's mean over class A and over class B heads
  double gap = 0;       // b - a
  double se = 0;        // its standard error, sqrt(sd_a^2 / n_a + sd_b^2 / n_b)
  int64_t n_a = 0, n_b = 0;
};

struct TextureGaps {
  Gap group;  // mean melanin over the skin mask
  Gap beard;  // melanin inside the beard mask minus skin outside it
};

struct GapClasses {
  ClassPair group_a{"ethnicity", "g1"}, group_b{"ethnicity", "g6"};
  ClassPair beard_a{"gender", "female"}, beard_b{"gender", "male"};
};

// Per-head figures of M maps [N, 3, R, R] with the masks of `maps` ("skin", "beard" at R): mean melanin over the
// skin, and beard-inside minus beard-outside melanin. Errors name the missing mask.
std::pair<std::vector<double>, std::vector<double>> melanin_figures(const Tensor& M, const data::MapData& masks);

// The gaps on the dataset's own M maps of `split` subjects (labels from `labels`, the same file).
TextureGaps dataset_texture_gaps(const data::MapData& maps, const data::GeometryData& labels, uint8_t split,
                                 const GapClasses& classes = {});

// The gaps on `count` generated heads per class: head i of the k-th class (group A, group B, beard A, beard B) draws
// z_g then z_t from random stream (seed, k count + i).
TextureGaps model_texture_gaps(stylegan2::TextureGenerator& G, const mesh_vae::GeometryGenerator& F,
                               const data::MapData& masks, int64_t count, uint64_t seed, double psi = 1.0,
                               const GapClasses& classes = {});

}  // namespace hf::eval
