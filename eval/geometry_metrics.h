// The geometry generator's figures (issue 6 "Figures"; spec §10.20: mean per-vertex Euclidean distance in cm):
// held-out reconstruction error (encode μ -> decode) overall and per part, beside the data-data nearest-neighbour
// distance; the part-control figure of Aliari et al. 2023 (how far the vertices outside a part move when only that
// part's latent block is resampled, as a fraction of how far the part's own vertices move); class-conditional
// samples against the class means.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "datasets/dataset/head_dataset.h"
#include "framework/core/rng.h"
#include "framework/core/tensor.h"
#include "models/mesh_vae/geometry_generator.h"

namespace hf::eval {

// Per-vertex Euclidean distances between two vertex sets [N, V, 3] -> float64 [N, V].
Tensor vertex_distances(const Tensor& a, const Tensor& b);

struct ReconstructionReport {
  int64_t subjects = 0;
  double mean_cm = 0.0;                 // mean over subjects and vertices
  std::vector<double> part_mean_cm;     // [P] mean over the part's vertices, part_names() order
  std::vector<double> vertex_mean_cm;   // [V] mean over subjects (the heat map)
  double nearest_neighbour_cm = -1.0;   // each evaluated subject -> nearest reference subject; -1 without references
};

// Encodes (μ) and decodes each of `vertices` [N, V, 3] (cm) and measures the distance to itself. With `references`
// [M, V, 3], also the mean over the N subjects of the mean per-vertex distance to the nearest reference (the
// data-data nearest-neighbour distance; pass the training subjects: the two sets are disjoint).
ReconstructionReport reconstruction_error(const mesh_vae::GeometryGenerator& g, const data::HeadTemplate& t, const Tensor& vertices,
                                          const Tensor& references = {});

// The nearest-neighbour distance alone: for each query [N, V, 3], the smallest mean per-vertex distance to a
// reference [M, V, 3]; returns the mean over queries. With `exclude_same_index`, query i is not compared with
// reference i (queries and references the same set).
double nearest_neighbour_distance(const Tensor& queries, const Tensor& references, bool exclude_same_index = false);
// The same, per query (the distance of each query to its nearest reference), for bootstrap intervals.
std::vector<double> nearest_neighbour_distances(const Tensor& queries, const Tensor& references,
                                                bool exclude_same_index = false);

// A per-vertex error over the template's UV atlas as a colour image float32 [3, res, res] (sRGB-encoded values):
// a black -> purple -> orange -> yellow ramp from 0 to `max_value`, grey where no chart covers the texel.
Tensor error_heat_map(const data::HeadTemplate& t, const std::vector<double>& vertex_error, double max_value, int64_t res);

struct PartControlRow {
  std::string part;
  double inside_cm = 0.0;   // mean movement of the part's own vertices
  double outside_cm = 0.0;  // mean movement of every other vertex
  double ratio() const { return inside_cm > 0.0 ? outside_cm / inside_cm : 0.0; }
};

// For each base latent (rows of `base` [N, D]) and each part: the part's block resampled from `dist` (the prior or
// the training subjects' statistics), both latents decoded, the per-vertex movement averaged inside and outside the
// part (over base latents too). Draws from `gen` in order base-major, part-minor.
std::vector<PartControlRow> part_control(const mesh_vae::GeometryGenerator& g, const Tensor& base, const mesh_vae::SamplingDistribution& dist,
                                         Generator& gen);

struct ClassSampleRow {
  std::string label, value;
  int64_t data_subjects = 0;           // subjects of this value in the data given
  double to_own_mean_cm = 0.0;         // mean shape of the class-conditional samples -> the class's data mean
  double to_nearest_other_cm = -1.0;   // -> the nearest other value's data mean (-1 when the label has one value)
  std::string nearest_other;
  double own_to_nearest_other_cm = -1.0;  // the data means' own separation (the scale to compare with)
};

// For every value of every label the model knows that has subjects among `subjects` of `data` and a sampling
// distribution: `samples` class-conditional draws (truncation 1) decoded and averaged, compared with the data means
// of every value of that label.
std::vector<ClassSampleRow> class_samples(const mesh_vae::GeometryGenerator& g, const data::GeometryData& data,
                                          const std::vector<int64_t>& subjects, int64_t samples, Generator& gen);

}  // namespace hf::eval
