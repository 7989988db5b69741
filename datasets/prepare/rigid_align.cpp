// Kabsch rigid alignment (rotation + translation, no scale); see rigid_align.h.
#include "datasets/prepare/rigid_align.h"

#include <Eigen/Dense>
#include <cmath>

#include "framework/core/error.h"

namespace hf::data {

std::array<float, 3> RigidTransform::apply(const std::array<float, 3>& x) const {
  std::array<float, 3> y{};
  for (int r = 0; r < 3; ++r)
    y[r] = static_cast<float>(rotation[r][0] * x[0] + rotation[r][1] * x[1] + rotation[r][2] * x[2] + translation[r]);
  return y;
}

RigidTransform kabsch_align(const std::vector<std::array<float, 3>>& source,
                            const std::vector<std::array<float, 3>>& target) {
  HF_CHECK(source.size() == target.size(), "rigid alignment: ", source.size(), " source vertices for ", target.size(),
           " template vertices (they must correspond one to one)");
  HF_CHECK(source.size() >= 3, "rigid alignment: needs at least 3 corresponding vertices, got ", source.size());
  const size_t n = source.size();
  Eigen::Vector3d cs = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    cs += Eigen::Vector3d(source[i][0], source[i][1], source[i][2]);
    ct += Eigen::Vector3d(target[i][0], target[i][1], target[i][2]);
  }
  cs /= static_cast<double>(n);
  ct /= static_cast<double>(n);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // covariance Σ (s - cs)(t - ct)^T
  double before = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d s(source[i][0], source[i][1], source[i][2]), t(target[i][0], target[i][1], target[i][2]);
    H += (s - cs) * (t - ct).transpose();
    before += (s - t).squaredNorm();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // A reflection would fit better for mirrored input; the sign flip keeps R a rotation.
  const double d = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixV() * Eigen::Vector3d(1, 1, d).asDiagonal() * svd.matrixU().transpose();
  const Eigen::Vector3d t = ct - R * cs;
  RigidTransform out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.rotation[r][c] = R(r, c);
    out.translation[r] = t(r);
  }
  double after = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d s(source[i][0], source[i][1], source[i][2]), q(target[i][0], target[i][1], target[i][2]);
    after += (R * s + t - q).squaredNorm();
  }
  out.rms_before = std::sqrt(before / static_cast<double>(n));
  out.rms_after = std::sqrt(after / static_cast<double>(n));
  return out;
}

std::vector<std::array<float, 3>> apply_transform(const RigidTransform& t, const std::vector<std::array<float, 3>>& source) {
  std::vector<std::array<float, 3>> out(source.size());
  for (size_t i = 0; i < source.size(); ++i) out[i] = t.apply(source[i]);
  return out;
}

}  // namespace hf::data
