// Kabsch rigid alignment (datasets/prepare/rigid_align.h).
#include "datasets/prepare/rigid_align.h"

#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/rng.h"
#include "tests/support/op_check.h"

namespace hf::data {
namespace {

std::vector<std::array<float, 3>> cloud(int n, uint64_t seed) {
  Generator g(seed);
  std::vector<std::array<float, 3>> p(n);
  for (auto& v : p) v = {float(g.normal() * 10), float(g.normal() * 10), float(g.normal() * 5)};
  return p;
}

TEST(RigidAlign, RecoversARotationAndTranslation) {
  const auto target = cloud(200, 1);
  const double a = 0.7, c = std::cos(a), s = std::sin(a);
  std::vector<std::array<float, 3>> source(target.size());
  for (size_t i = 0; i < target.size(); ++i) {  // source = R^T (target - t)
    const auto& q = target[i];
    const double x = q[0] - 1.0, y = q[1] + 2.0, z = q[2] - 3.0;
    source[i] = {float(c * x + s * y), float(-s * x + c * y), float(z)};
  }
  const RigidTransform t = kabsch_align(source, target);
  EXPECT_GT(t.rms_before, 1.0);
  EXPECT_LT(t.rms_after, 1e-4);
  EXPECT_NEAR(t.rotation[0][0], c, 1e-6);
  EXPECT_NEAR(t.rotation[1][0], s, 1e-6);
  EXPECT_NEAR(t.translation[0], 1.0, 1e-5);
  const auto aligned = apply_transform(t, source);
  for (size_t i = 0; i < target.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(aligned[i][k], target[i][k], 1e-3);
}

TEST(RigidAlign, NeverReflectsNorScales) {
  const auto target = cloud(100, 2);
  auto mirrored = target;
  for (auto& v : mirrored) v = {-2.f * v[0], 2.f * v[1], 2.f * v[2]};
  const RigidTransform t = kabsch_align(mirrored, target);
  const auto& R = t.rotation;
  const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) - R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                     R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
  EXPECT_NEAR(det, 1.0, 1e-9);
  EXPECT_GT(t.rms_after, 1.0);  // a rotation cannot undo a mirror and a scale
}

TEST(RigidAlign, MismatchedCountsAreErrors) {
  test::expect_error([] { kabsch_align(cloud(5, 1), cloud(6, 1)); }, {"5 source", "6 template"});
  test::expect_error([] { kabsch_align(cloud(2, 1), cloud(2, 1)); }, {"at least 3"});
}

}  // namespace
}  // namespace hf::data
