// Chebyshev spectral graph convolution (Defferrard et al. 2016, as used by COMA, Ranjan et al. 2018, and by
// Aliari et al. 2023; spec §2.1): y = sum_{k<K} T_k(L~) x W_k + b with T_0 = x, T_1 = L~ x,
// T_k = 2 L~ T_{k-1} - T_{k-2}. Parameter names follow PyTorch Geometric's ChebConv: `lins.<k>.weight`
// [out, in] (bias-free linear maps) and `bias` [out].
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "framework/core/rng.h"
#include "framework/nn/module.h"
#include "framework/ops/sparse.h"

namespace hf::mesh_vae {

class ChebConv : public Module {
 public:
  // laplacian: the scaled Laplacian L~ (V x V) of the graph this layer runs on; K >= 1 hops.
  // Weights Xavier-uniform, bias zero (Aliari et al.'s initialisation).
  ChebConv(SparseMatrixPtr laplacian, int64_t in_channels, int64_t out_channels, int64_t K, Generator& gen,
           DType dtype = DType::f32);

  // x: [V, in] or [B, V, in] -> [V, out] or [B, V, out]. Differentiable (twice) in x and the parameters.
  Tensor forward(const Tensor& x) const;
  Tensor operator()(const Tensor& x) const { return forward(x); }
  std::string describe() const;  // "ChebConv(3 -> 16, K=6, V=812)"

  int64_t in_channels, out_channels, K;
  SparseMatrixPtr laplacian;
  std::vector<Tensor> weights;  // K tensors [out, in]
  Tensor bias;                  // [out]
};

}  // namespace hf::mesh_vae
