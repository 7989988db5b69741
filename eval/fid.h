// FID and KID on feature matrices (spec §9.1; paper Table 1): the statistics and the Fréchet distance as
// pytorch-fid's fid_score.py computes them, and the Kernel Inception Distance (Bińkowski et al. 2018) as
// clean-fid / torch-fidelity do, for the small sample counts of CPU runs. All in double precision.
#pragma once
#include <Eigen/Dense>
#include <cstdint>

#include "framework/core/tensor.h"

namespace hf::eval {

// pytorch-fid's calculate_activation_statistics: mu = the mean row, sigma = np.cov(rowvar=False) (N - 1).
struct FeatureStatistics {
  Eigen::VectorXd mu;
  Eigen::MatrixXd sigma;
  int64_t samples = 0;  // N, or 0 where the statistics were read from a file without it
  // (x - mu) / sqrt(N - 1), N x D, kept when the statistics come from features: sigma = centred^T centred, which
  // gives the exact low-rank route to Tr((sigma1 sigma2)^(1/2)) when N < D. Empty for .npz statistics.
  Eigen::MatrixXd centred;
};

// features [N, D], N >= 2, every value finite (errors name `what`).
FeatureStatistics feature_statistics(const Tensor& features, const std::string& what = "features");
// A feature tensor [N, D] as a row-major N x D float64 matrix (checks as above, N >= 1).
Eigen::MatrixXd feature_matrix(const Tensor& features, const std::string& what = "features");

struct FrechetDistance {
  double fid = 0.0;
  double mean_term = 0.0;   // ||mu1 - mu2||^2
  double trace_sqrt = 0.0;  // Tr((sigma1 sigma2)^(1/2))
  bool eps_fallback = false;  // eps was added to both diagonals (pytorch-fid's retry)
  bool low_rank = false;      // the trace came from the features' SVD route
};

// ||mu1 - mu2||^2 + Tr(sigma1) + Tr(sigma2) - 2 Tr((sigma1 sigma2)^(1/2)). The trace of the square root is the sum
// of the square roots of sigma1 sigma2's eigenvalues, the number scipy.linalg.sqrtm's trace gives, taken without its
// complex Schur form:
//   - from features with N1 + N2 <= D (the CPU-size case: tens to hundreds of renders, D = 2048): exactly, as the
//     sum of the singular values of C1 C2^T (C the centred features / sqrt(N - 1)), an N1 x N2 SVD;
//   - otherwise as Tr((S sigma2 S)^(1/2)) with S = sigma1^(1/2), by two symmetric eigendecompositions; eigenvalues
//     below the rounding floor (D * machine epsilon * the largest) count as 0.
// As pytorch-fid, when that is not finite it retries with eps added to both diagonals (eigen route). Mismatched
// sizes, non-square or non-finite inputs: hf::Error naming `a_what` / `b_what`.
// allow_low_rank = false forces the eigen route (the tests compare the two).
FrechetDistance frechet_distance(const FeatureStatistics& a, const FeatureStatistics& b, double eps = 1e-6,
                                 const std::string& a_what = "A", const std::string& b_what = "B",
                                 bool allow_low_rank = true);

// The unbiased MMD^2 with the cubic polynomial kernel k(x, y) = (x.y / d + 1)^3 between the rows of x and y (same
// count m >= 2, same d): off-diagonal means of k(x, x) and k(y, y), minus twice the mean of k(x, y).
double mmd2_unbiased(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y);

struct KernelDistance {
  double mean = 0.0, std = 0.0;  // over the subsets (std with ddof 0, as torch-fidelity)
  int64_t subsets = 0, subset_size = 0;
};

// KID: mmd2_unbiased on `subsets` pairs of random subsets of subset_size rows (without replacement; subset_size is
// capped at the smaller row count, which must be >= 2), drawn by a PCG32 stream seeded with `seed`.
KernelDistance kernel_inception_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int64_t subsets,
                                         int64_t subset_size, uint64_t seed);

}  // namespace hf::eval
