// FID and KID (eval/fid.h; spec §9.1): FID(X, X) = 0, symmetry, the closed forms for Gaussians (equal covariances:
// ||dmu||^2; diagonal ones: sum (sqrt a - sqrt b)^2 too), pytorch-fid's own number (scipy sqrtm) on the committed
// .npz statistics, N - 1 statistics; KID's estimator unbiased on equal distributions (where the biased one is not)
// and positive under a shift; the .npy / .npz readers and their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "eval/fid.h"
#include "framework/core/error.h"
#include "framework/core/rng.h"
#include "framework/io/npy/npy.h"
#include "tests/support/fixtures.h"
#include "tests/support/temp_dir.h"

namespace hf::eval {
namespace {

Tensor gaussian_features(int64_t n, int64_t d, double shift, uint64_t seed) {
  Generator gen(seed, 0);
  std::vector<double> v(static_cast<size_t>(n * d));
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = 0; j < d; ++j) v[i * d + j] = gen.normal() * (1.0 + 0.3 * j) + shift;
  return Tensor::from_vector<double>(v, {n, d});
}

void expect_error(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no error (expected one mentioning '" << needle << "')";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Fid, OfASetWithItselfIsZero) {
  const FeatureStatistics s = feature_statistics(gaussian_features(40, 6, 0.0, 1));
  const FrechetDistance d = frechet_distance(s, s);
  EXPECT_NEAR(d.fid, 0.0, 1e-9);
  EXPECT_FALSE(d.eps_fallback);
}

TEST(Fid, IsSymmetric) {
  const FeatureStatistics a = feature_statistics(gaussian_features(40, 6, 0.0, 1));
  const FeatureStatistics b = feature_statistics(gaussian_features(25, 6, 0.4, 2));
  const double ab = frechet_distance(a, b).fid, ba = frechet_distance(b, a).fid;
  EXPECT_GT(ab, 0.1);
  EXPECT_NEAR(ab, ba, 1e-10 * ab);
}

TEST(Fid, LowRankRouteMatchesEigenRoute) {
  // N1 + N2 <= D: the SVD of the centred features' cross product, exact where the covariances are rank-deficient.
  const FeatureStatistics a = feature_statistics(gaussian_features(10, 40, 0.0, 1));
  const FeatureStatistics b = feature_statistics(gaussian_features(12, 40, 0.3, 2));
  const FrechetDistance low = frechet_distance(a, b), eig = frechet_distance(a, b, 1e-6, "A", "B", false);
  EXPECT_TRUE(low.low_rank);
  EXPECT_FALSE(eig.low_rank);
  EXPECT_NEAR(low.fid, eig.fid, 1e-8 * low.fid);
  EXPECT_NEAR(frechet_distance(a, a).fid, 0.0, 1e-12 * a.sigma.trace());
  EXPECT_NEAR(frechet_distance(a, a, 1e-6, "A", "B", false).fid, 0.0, 1e-9 * a.sigma.trace());
}

TEST(Fid, GaussianClosedForms) {
  FeatureStatistics a, b;
  Generator gen(3, 0);
  const int64_t d = 5;
  Eigen::MatrixXd r(d, d);
  for (int64_t i = 0; i < d * d; ++i) r.data()[i] = gen.normal();
  a.sigma = b.sigma = r * r.transpose() + Eigen::MatrixXd::Identity(d, d);
  a.mu = Eigen::VectorXd::Zero(d);
  b.mu = Eigen::VectorXd::LinSpaced(d, 0.5, 2.5);
  EXPECT_NEAR(frechet_distance(a, b).fid, b.mu.squaredNorm(), 1e-9 * b.mu.squaredNorm());
  // Diagonal covariances: sum (sqrt a_i - sqrt b_i)^2 on top of the mean term.
  Eigen::VectorXd da(d), db(d);
  da << 1.0, 4.0, 0.25, 9.0, 2.0;
  db << 4.0, 1.0, 1.0, 9.0, 0.5;
  a.sigma = da.asDiagonal();
  b.sigma = db.asDiagonal();
  const double want = b.mu.squaredNorm() + (da.cwiseSqrt() - db.cwiseSqrt()).squaredNorm();
  EXPECT_NEAR(frechet_distance(a, b).fid, want, 1e-10 * want);
}

TEST(Fid, MatchesPytorchFidOnItsStatisticsFiles) {
  const test::Fixture fx = test::Fixture::named("inception/fid_reference");
  auto stats = [&](const std::string& file, const std::string& key) {
    FeatureStatistics s;
    for (const auto& [name, t] : io::read_npz(test::fixtures_dir() / "inception" / file)) {
      if (name == "mu") s.mu = Eigen::Map<const Eigen::VectorXd>(t.to_double_vector().data(), t.numel());
      if (name == "sigma") {
        const std::vector<double> v = t.to_double_vector();
        s.sigma = Eigen::Map<const Eigen::MatrixXd>(v.data(), t.size(0), t.size(1));  // symmetric
      }
    }
    // The archive holds what numpy wrote (np.savez for a, np.savez_compressed for b).
    EXPECT_EQ(std::vector<double>(s.mu.data(), s.mu.data() + s.mu.size()), fx.get("mu_" + key).to_double_vector());
    return s;
  };
  const double got = frechet_distance(stats("stats_a.npz", "a"), stats("stats_b.npz", "b")).fid;
  EXPECT_NEAR(got, fx.number("fid"), 1e-9 * fx.number("fid"));
}

TEST(Fid, StatisticsUseNMinusOne) {
  const FeatureStatistics s = feature_statistics(Tensor::from_values({0.0, 1.0, 2.0, 3.0}, {2, 2}, DType::f64));
  EXPECT_DOUBLE_EQ(s.mu[0], 1.0);
  EXPECT_DOUBLE_EQ(s.mu[1], 2.0);
  EXPECT_DOUBLE_EQ(s.sigma(0, 0), 2.0);  // ((0 - 1)^2 + (2 - 1)^2) / (2 - 1)
  EXPECT_DOUBLE_EQ(s.sigma(0, 1), 2.0);
  EXPECT_EQ(s.samples, 2);
}

TEST(Fid, BadInputIsNamed) {
  const FeatureStatistics a = feature_statistics(gaussian_features(10, 4, 0.0, 1));
  const FeatureStatistics b = feature_statistics(gaussian_features(10, 3, 0.0, 2));
  expect_error([&] { frechet_distance(a, b, 1e-6, "run/a.npz", "run/b.npz"); }, "run/a.npz has 4-D statistics");
  FeatureStatistics bad = a;
  bad.sigma = Eigen::MatrixXd::Zero(4, 3);
  expect_error([&] { frechet_distance(bad, a, 1e-6, "x.npz"); }, "x.npz: sigma is 4 x 3");
  bad = a;
  bad.mu[1] = std::nan("");
  expect_error([&] { frechet_distance(a, bad, 1e-6, "A", "y.npz"); }, "y.npz: mu or sigma holds NaN");
  expect_error([&] { feature_statistics(gaussian_features(1, 4, 0.0, 1), "one.npy"); }, "one.npy: 1 feature row");
  expect_error([&] { feature_statistics(Tensor::zeros({4}), "flat.npy"); }, "flat.npy: features float32[4]");
}

// The biased estimator (diagonals included), for the contrast.
double mmd2_biased(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  const double d = static_cast<double>(x.cols());
  auto k = [d](const Eigen::MatrixXd& p, const Eigen::MatrixXd& q) {
    return ((p * q.transpose()).array() / d + 1.0).cube().mean();
  };
  return k(x, x) + k(y, y) - 2.0 * k(x, y);
}

TEST(Kid, UnbiasedOnEqualDistributions) {
  const int reps = 300;
  double sum = 0, sum2 = 0, biased = 0;
  for (int r = 0; r < reps; ++r) {
    const Eigen::MatrixXd x = feature_matrix(gaussian_features(12, 4, 0.0, 100 + 2 * r));
    const Eigen::MatrixXd y = feature_matrix(gaussian_features(12, 4, 0.0, 101 + 2 * r));
    const double v = mmd2_unbiased(x, y);
    sum += v;
    sum2 += v * v;
    biased += mmd2_biased(x, y);
  }
  const double mean = sum / reps, se = std::sqrt((sum2 / reps - mean * mean) / reps);
  EXPECT_LT(std::abs(mean), 3.0 * se) << "mean " << mean << ", standard error " << se;
  EXPECT_GT(biased / reps, 10.0 * se) << "the biased estimator should sit well above 0";
}

TEST(Kid, PositiveUnderAShiftAndReproducible) {
  const Eigen::MatrixXd a = feature_matrix(gaussian_features(60, 4, 0.0, 1));
  const Eigen::MatrixXd b = feature_matrix(gaussian_features(50, 4, 0.8, 2));
  const KernelDistance k = kernel_inception_distance(a, b, 20, 1000, 5);
  EXPECT_EQ(k.subset_size, 50);  // capped at the smaller set
  EXPECT_GT(k.mean, 5.0 * k.std / std::sqrt(20.0));
  const KernelDistance again = kernel_inception_distance(a, b, 20, 1000, 5);
  EXPECT_EQ(k.mean, again.mean);
  // Another draw of a's distribution (not a itself: subsets sharing rows pull the estimate below 0).
  const KernelDistance same =
      kernel_inception_distance(a, feature_matrix(gaussian_features(50, 4, 0.0, 3)), 20, 1000, 5);
  EXPECT_LT(std::abs(same.mean), k.mean / 5.0);
  expect_error([&] { kernel_inception_distance(a, feature_matrix(gaussian_features(5, 3, 0, 1)), 2, 4, 0); },
               "4 and 3 columns");
}

class NpyTest : public test::TempDirTest {};

TEST_F(NpyTest, RoundTripAndErrors) {
  const Tensor t = gaussian_features(3, 5, 0.0, 1);
  io::write_npy(dir_ / "f.npy", t);
  const Tensor back = io::read_npy(dir_ / "f.npy");
  EXPECT_EQ(back.shape(), (Shape{3, 5}));
  EXPECT_EQ(back.to_double_vector(), t.to_double_vector());
  {
    std::ifstream in(dir_ / "f.npy", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(bytes.find("\n") + 1, 128u);  // header padded to 64 bytes
    std::ofstream(dir_ / "cut.npy", std::ios::binary) << bytes.substr(0, bytes.size() - 8);
    std::string fortran = bytes;
    fortran.replace(fortran.find("False"), 5, "True ");
    std::ofstream(dir_ / "fortran.npy", std::ios::binary) << fortran;
  }
  expect_error([&] { io::read_npy(dir_ / "cut.npy"); }, "cut.npy: holds 112 data bytes");
  expect_error([&] { io::read_npy(dir_ / "fortran.npy"); }, "fortran.npy: a Fortran-order array");
  expect_error([&] { io::read_npy(dir_ / "none.npy"); }, "none.npy: no such file");
  std::ofstream(dir_ / "junk.npz") << "not a zip";
  expect_error([&] { io::read_npz(dir_ / "junk.npz"); }, "junk.npz: not a readable .npz");
}

}  // namespace
}  // namespace hf::eval
