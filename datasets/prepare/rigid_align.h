// Rigid alignment of a mesh to the template (issue 5, "prepare": each subject is aligned to the template by rotation
// and translation, no scale): the Kabsch (1976) least-squares rotation over corresponding vertices, with the
// reflection case excluded (det R = +1). `prepare` aligns every subject with it and `encode` aligns its input mesh
// the same way, so an encoded mesh sits in the frame the geometry model was trained in.
#pragma once
#include <array>
#include <vector>

namespace hf::data {

struct RigidTransform {
  std::array<std::array<double, 3>, 3> rotation{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};  // row-major R
  std::array<double, 3> translation{0, 0, 0};                                          // t
  double rms_before = 0.0, rms_after = 0.0;  // root mean square vertex distance to the target, cm
  // x' = R x + t
  std::array<float, 3> apply(const std::array<float, 3>& x) const;
};

// The rotation R and translation t minimising Σ |R source_i + t − target_i|² over corresponding vertices (same count,
// at least 3, not all collinear for a unique answer). hf::Error when the counts differ or are below 3.
RigidTransform kabsch_align(const std::vector<std::array<float, 3>>& source,
                            const std::vector<std::array<float, 3>>& target);

// source mapped by the transform.
std::vector<std::array<float, 3>> apply_transform(const RigidTransform& t, const std::vector<std::array<float, 3>>& source);

}  // namespace hf::data
