#include "eval/fid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/rng.h"

namespace hf::eval {

namespace {

// Eigenvalues of a symmetric PSD matrix with those under the rounding floor (negative ones included) set to 0:
// summing square roots of 2,000 rounding-noise eigenvalues of a rank-deficient covariance would add up.
Eigen::VectorXd psd_eigenvalues(const Eigen::VectorXd& ev) {
  const double top = ev.size() ? std::max(ev.maxCoeff(), 0.0) : 0.0;
  const double floor = static_cast<double>(ev.size()) * std::numeric_limits<double>::epsilon() * top;
  return ev.unaryExpr([floor](double v) { return v > floor ? v : 0.0; });
}

// Tr(m^(1/2)) of a symmetric PSD matrix; NaN when the solver fails.
double trace_sqrt_psd(const Eigen::MatrixXd& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) return std::nan("");
  return psd_eigenvalues(es.eigenvalues()).cwiseSqrt().sum();
}

// Tr((s1 s2)^(1/2)) = Tr((S s2 S)^(1/2)), S = s1^(1/2).
double trace_sqrt_product(const Eigen::MatrixXd& s1, const Eigen::MatrixXd& s2) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(s1);
  if (es.info() != Eigen::Success) return std::nan("");
  const Eigen::VectorXd root = psd_eigenvalues(es.eigenvalues()).cwiseSqrt();
  const Eigen::MatrixXd S = es.eigenvectors() * root.asDiagonal() * es.eigenvectors().transpose();
  Eigen::MatrixXd m = S * s2 * S;
  m = 0.5 * (m + m.transpose()).eval();  // symmetric up to rounding: make it exactly so
  return trace_sqrt_psd(m);
}

void check_statistics(const FeatureStatistics& s, const std::string& what) {
  const Eigen::Index d = s.mu.size();
  HF_CHECK(d > 0, what, ": empty mu");
  HF_CHECK(s.sigma.rows() == d && s.sigma.cols() == d, what, ": sigma is ", s.sigma.rows(), " x ", s.sigma.cols(),
           ", expected ", d, " x ", d, " to match mu's ", d, " entries");
  HF_CHECK(s.mu.allFinite() && s.sigma.allFinite(), what, ": mu or sigma holds NaN or Inf");
}

}  // namespace

Eigen::MatrixXd feature_matrix(const Tensor& f, const std::string& what) {
  HF_CHECK(f.dim() == 2 && f.size(0) >= 1 && f.size(1) >= 1, what, ": features ", f.describe(),
           ", expected [N, D] with N, D >= 1");
  HF_CHECK(is_floating(f.dtype()), what, ": features ", f.describe(), ", expected float32 or float64");
  const std::vector<double> v = f.to_double_vector();
  Eigen::MatrixXd m = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      v.data(), f.size(0), f.size(1));
  HF_CHECK(m.allFinite(), what, ": features hold NaN or Inf");
  return m;
}

FeatureStatistics feature_statistics(const Tensor& features, const std::string& what) {
  const Eigen::MatrixXd x = feature_matrix(features, what);
  HF_CHECK(x.rows() >= 2, what, ": ", x.rows(), " feature row(s); statistics need at least 2");
  FeatureStatistics s;
  s.samples = x.rows();
  s.mu = x.colwise().mean().transpose();
  const Eigen::MatrixXd c = x.rowwise() - s.mu.transpose();
  s.centred = c / std::sqrt(static_cast<double>(x.rows() - 1));
  s.sigma = s.centred.transpose() * s.centred;
  return s;
}

FrechetDistance frechet_distance(const FeatureStatistics& a, const FeatureStatistics& b, double eps,
                                 const std::string& a_what, const std::string& b_what, bool allow_low_rank) {
  check_statistics(a, a_what);
  check_statistics(b, b_what);
  HF_CHECK(a.mu.size() == b.mu.size(), a_what, " has ", a.mu.size(), "-D statistics, ", b_what, " ", b.mu.size(),
           "-D: both must come from the same features");
  FrechetDistance r;
  r.mean_term = (a.mu - b.mu).squaredNorm();
  const Eigen::Index n1 = a.centred.rows(), n2 = b.centred.rows(), d = a.mu.size();
  r.low_rank = allow_low_rank && n1 > 0 && n2 > 0 && a.centred.cols() == d && b.centred.cols() == d && n1 + n2 <= d;
  if (r.low_rank) {
    // The nonzero eigenvalues of C1^T C1 C2^T C2 are those of (C1 C2^T)(C1 C2^T)^T: squared singular values.
    const Eigen::MatrixXd cross = a.centred * b.centred.transpose();
    r.trace_sqrt = Eigen::BDCSVD<Eigen::MatrixXd>(cross).singularValues().sum();
  } else {
    r.trace_sqrt = trace_sqrt_product(a.sigma, b.sigma);
  }
  if (!std::isfinite(r.trace_sqrt)) {
    r.low_rank = false;
    const Eigen::MatrixXd offset = Eigen::MatrixXd::Identity(a.mu.size(), a.mu.size()) * eps;
    r.trace_sqrt = trace_sqrt_product(a.sigma + offset, b.sigma + offset);
    r.eps_fallback = true;
  }
  HF_CHECK(std::isfinite(r.trace_sqrt), "FID between ", a_what, " and ", b_what,
           ": the covariance product's square root is not finite, even with eps = ", eps, " on the diagonals");
  r.fid = r.mean_term + a.sigma.trace() + b.sigma.trace() - 2.0 * r.trace_sqrt;
  return r;
}

double mmd2_unbiased(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  HF_CHECK(x.rows() == y.rows() && x.rows() >= 2 && x.cols() == y.cols() && x.cols() >= 1,
           "mmd2_unbiased: expected two m x d sets with m >= 2, got ", x.rows(), " x ", x.cols(), " and ", y.rows(),
           " x ", y.cols());
  const double m = static_cast<double>(x.rows()), d = static_cast<double>(x.cols());
  auto kernel = [d](const Eigen::MatrixXd& p, const Eigen::MatrixXd& q) {
    return ((p * q.transpose()).array() / d + 1.0).cube().matrix().eval();
  };
  const Eigen::MatrixXd kxx = kernel(x, x), kyy = kernel(y, y), kxy = kernel(x, y);
  const double off_xx = kxx.sum() - kxx.trace(), off_yy = kyy.sum() - kyy.trace();
  return (off_xx + off_yy) / (m * (m - 1.0)) - 2.0 * kxy.sum() / (m * m);
}

KernelDistance kernel_inception_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int64_t subsets,
                                         int64_t subset_size, uint64_t seed) {
  HF_CHECK(a.cols() == b.cols(), "KID: the two feature sets have ", a.cols(), " and ", b.cols(), " columns");
  HF_CHECK(subsets >= 1 && subset_size >= 2, "KID: expected subsets >= 1 and subset size >= 2, got ", subsets,
           " and ", subset_size);
  const int64_t m = std::min<int64_t>({subset_size, a.rows(), b.rows()});
  HF_CHECK(m >= 2, "KID: needs at least 2 feature rows in each set, got ", a.rows(), " and ", b.rows());
  Generator gen(seed, 0);
  // The first m entries of a partial Fisher-Yates shuffle: m distinct rows.
  auto draw = [&](const Eigen::MatrixXd& f) {
    std::vector<int64_t> idx(static_cast<size_t>(f.rows()));
    std::iota(idx.begin(), idx.end(), 0);
    Eigen::MatrixXd out(m, f.cols());
    for (int64_t i = 0; i < m; ++i) {
      const int64_t j = i + static_cast<int64_t>(gen.below(static_cast<uint64_t>(f.rows() - i)));
      std::swap(idx[i], idx[j]);
      out.row(i) = f.row(idx[i]);
    }
    return out;
  };
  std::vector<double> values;
  for (int64_t s = 0; s < subsets; ++s) {
    const Eigen::MatrixXd x = draw(a), y = draw(b);
    values.push_back(mmd2_unbiased(x, y));
  }
  KernelDistance r;
  r.subsets = subsets;
  r.subset_size = m;
  r.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  double ss = 0.0;
  for (double v : values) ss += (v - r.mean) * (v - r.mean);
  r.std = std::sqrt(ss / static_cast<double>(values.size()));
  return r;
}

}  // namespace hf::eval
