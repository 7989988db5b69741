// Principal components of flattened maps through the Gram matrix (spec §1.2, issue 5): the skin-colour map A is the
// projection of C onto the mean and the first K components fitted on the training split. The evaluation reuses it.
//
// With N samples of dimension D (N << D), the N x N Gram matrix G = (X - mu)(X - mu)^T is eigendecomposed
// (Eigen::SelfAdjointEigenSolver, in double) and the components are U = (X - mu)^T V Lambda^{-1/2}, so U^T U = I.
// Components whose eigenvalue is below 1e-10 of the largest (the centred data has rank <= N - 1) are dropped:
// `components` may have fewer rows than asked for, and with at most K samples the projection reproduces every
// training sample exactly (to rounding).
#pragma once
#include <cstdint>
#include <vector>

#include "framework/core/tensor.h"

namespace hf::data {

struct PcaBasis {
  Tensor mean;                     // float32 [D]
  Tensor components;               // float32 [K, D], orthonormal rows, by decreasing variance
  std::vector<double> variances;   // [K]: eigenvalue / (N - 1), the variance along each component
  int64_t requested = 0;           // the K asked for

  int64_t dim() const { return mean.defined() ? mean.numel() : 0; }
  int64_t size() const { return components.defined() ? components.size(0) : 0; }
};

// Fits the mean and up to k components of the rows of x (float32 or float64 [N, D], N >= 1).
PcaBasis fit_pca(const Tensor& x, int64_t k);

// Coefficients (x - mean) U^T: float32 [N, K] for x [N, D].
Tensor pca_coefficients(const PcaBasis& basis, const Tensor& x);
// mean + coefficients U: float32 [N, D] for coefficients [N, K].
Tensor pca_reconstruct(const PcaBasis& basis, const Tensor& coefficients);
// The projection mean + U U^T (x - mean): float32 [N, D] for x [N, D].
Tensor pca_project(const PcaBasis& basis, const Tensor& x);

}  // namespace hf::data
