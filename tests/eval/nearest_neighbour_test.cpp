// Nearest-neighbour L2 (eval/nearest_neighbour.h; spec §9.2): the blocked GEMM search finds known neighbours and
// their exact RMS distances for any block size, excludes self-matches for data-data, and names bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "eval/nearest_neighbour.h"
#include "framework/core/error.h"
#include "framework/core/rng.h"

namespace hf::eval {
namespace {

// References far apart (random in [0, 1]); query i = reference perm[i] plus a small offset.
struct KnownSet {
  Tensor refs, queries;
  std::vector<int64_t> perm;
  std::vector<double> rms;  // exact RMS of each query to its reference
};

KnownSet known_set(int64_t n, int64_t d) {
  Generator gen(9, 0);
  KnownSet s;
  std::vector<float> r(static_cast<size_t>(n * d)), q(r.size());
  for (float& v : r) v = static_cast<float>(gen.uniform());
  s.perm.resize(static_cast<size_t>(n));
  std::iota(s.perm.begin(), s.perm.end(), 0);
  for (int64_t i = n - 1; i > 0; --i) std::swap(s.perm[i], s.perm[gen.below(static_cast<uint64_t>(i + 1))]);
  for (int64_t i = 0; i < n; ++i) {
    double ss = 0;
    for (int64_t k = 0; k < d; ++k) {
      const float off = static_cast<float>(0.02 * (gen.uniform() - 0.5));
      const float ref = r[s.perm[i] * d + k];
      q[i * d + k] = ref + off;
      const double diff = static_cast<double>(q[i * d + k]) - ref;
      ss += diff * diff;
    }
    s.rms.push_back(std::sqrt(ss / d));
  }
  s.refs = Tensor::from_vector<float>(r, {n, 3, d / 3});
  s.queries = Tensor::from_vector<float>(q, {n, 3, d / 3});
  return s;
}

TEST(NearestNeighbour, FindsKnownNeighboursForAnyBlockSize) {
  const KnownSet s = known_set(37, 300);
  for (int64_t block : {1, 5, 16, 64}) {
    SCOPED_TRACE(block);
    const NearestRms r = nearest_rms_distance(s.queries, s.refs, false, block);
    double mean = 0;
    for (size_t i = 0; i < s.perm.size(); ++i) {
      EXPECT_EQ(r.nearest[i], s.perm[i]);
      EXPECT_NEAR(r.distance[i], s.rms[i], 1e-5);
      mean += s.rms[i];
    }
    EXPECT_NEAR(r.mean, mean / s.perm.size(), 1e-6);
  }
}

TEST(NearestNeighbour, DataDataExcludesSelf) {
  // Pairs (2k, 2k + 1) are each other's nearest neighbours once self-matches are excluded.
  const KnownSet s = known_set(10, 30);
  std::vector<float> v = s.refs.to_vector<float>();
  for (int64_t i = 1; i < 10; i += 2)
    for (int64_t k = 0; k < 30; ++k) v[i * 30 + k] = v[(i - 1) * 30 + k] + (k == 0 ? 0.01f : 0.0f);
  const Tensor x = Tensor::from_vector<float>(v, {10, 30});
  const NearestRms r = nearest_rms_distance(x, x, true, 4);
  for (int64_t i = 0; i < 10; ++i) {
    EXPECT_EQ(r.nearest[i], i ^ 1);
    EXPECT_NEAR(r.distance[i], 0.01 / std::sqrt(30.0), 1e-6);
  }
  EXPECT_NEAR(nearest_rms_distance(x, x, false).mean, 0.0, 1e-6);  // self included: every distance is 0
}

TEST(NearestNeighbour, BadInputIsNamed) {
  try {
    nearest_rms_distance(Tensor::zeros({2, 4}), Tensor::zeros({3, 5}));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("queries have 4 values a row, references 5"), std::string::npos) << e.what();
  }
  try {
    nearest_rms_distance(Tensor::zeros({1, 4}), Tensor::zeros({1, 4}), true);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("at least 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hf::eval
