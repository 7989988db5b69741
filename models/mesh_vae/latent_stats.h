// Class-conditional sampling of the geometry latent z_g (paper §3.1 "Sampling"; spec §2.2 [Seed] and §10.2): from
// the per-group statistics of the training subjects' encoder means μ that the geometry checkpoint stores (every
// label value and every combination of labels present; GeometryModel in geometry_model.h), z_g ~ N(μ_c, diag(T·σ_c)²)
// for a class request, z_g ~ N(0, I)·T without one.
//
// Fallback rule for a combination absent from the training data (or held by a single subject, which has no spread):
//   mean = global mean + Σ over the asked labels of (that label value's mean − global mean)   (additive main effects)
//   std  = root mean square of the asked label values' stds
// resolve() says so in its `warning`. An unknown label or value, or a value no training subject has, is an error
// listing the valid ones.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/rng.h"

namespace hf::mesh_vae {

// Asked classes: label name -> class name ("age" -> "old").
using ClassRequest = std::vector<std::pair<std::string, std::string>>;

struct LatentClassStat {
  ClassRequest classes;     // sorted by label name; empty for the whole training split
  int64_t count = 0;        // training subjects in it
  std::vector<float> mean;  // [D]
  std::vector<float> std;   // [D] population standard deviation
};

struct LatentLabel {
  std::string name;
  std::vector<std::string> classes;  // class names by value
};

// A resolved sampling distribution.
struct LatentGaussian {
  ClassRequest classes;     // as asked, sorted by label name; empty: the prior N(0, I)
  std::vector<float> mean;  // [D]
  std::vector<float> std;   // [D]
  bool fallback = false;    // the combination was absent and was combined from per-label statistics
  std::string warning;      // non-empty when fallback
};

class ClassLatentStats {
 public:
  // `groups` must hold the global group (empty classes) and every label value with training subjects.
  ClassLatentStats(std::vector<LatentLabel> labels, std::vector<LatentClassStat> groups);

  int64_t latent_dim() const { return latent_dim_; }
  const std::vector<LatentLabel>& labels() const { return labels_; }
  const LatentClassStat& global() const { return groups_[global_]; }
  const std::vector<LatentClassStat>& groups() const { return groups_; }
  // The group with exactly these classes (sorted by label name), or nullptr.
  const LatentClassStat* find(const ClassRequest& sorted_classes) const;

  // The distribution for a request (any order; each label at most once). Empty request: N(0, I).
  LatentGaussian resolve(const ClassRequest& asked) const;

 private:
  int64_t latent_dim_ = 0;
  std::vector<LatentLabel> labels_;
  std::vector<LatentClassStat> groups_;
  size_t global_ = 0;
};

// z = mean + truncation · std ⊙ ε, ε ~ N(0, I) drawn from `gen` (D normals in order). [D]
std::vector<float> sample_latent(const LatentGaussian& g, double truncation, Generator& gen);

// Parses "label=class" (the --class flag's form); an error naming the text when it has no '='.
std::pair<std::string, std::string> parse_class_flag(const std::string& text);

}  // namespace hf::mesh_vae
