// ChebConv: the fused Chebyshev basis (one pass over the recurrence) and one GEMM over its K terms (spec §2.1).
#include "models/mesh_vae/cheb_conv.h"

#include <sstream>
#include <utility>

#include "framework/core/error.h"
#include "framework/nn/init.h"
#include "framework/nn/module_list.h"
#include "framework/ops/concat.h"
#include "framework/ops/matmul.h"
#include "framework/ops/shape.h"

namespace hf::mesh_vae {

ChebConv::ChebConv(SparseMatrixPtr L, int64_t in, int64_t out, int64_t k, Generator& gen, DType dtype)
    : in_channels(in), out_channels(out), K(k), laplacian(std::move(L)) {
  HF_CHECK(laplacian != nullptr, "ChebConv: the Laplacian is null");
  HF_CHECK(laplacian->rows() == laplacian->cols(), "ChebConv: the Laplacian must be square, got ",
           laplacian->rows(), " x ", laplacian->cols());
  HF_CHECK(in > 0 && out > 0, "ChebConv: in_channels and out_channels must be positive, got ", in, " and ", out);
  HF_CHECK(k >= 1, "ChebConv: K (the number of Chebyshev terms) must be >= 1, got ", k);
  // PyTorch Geometric's dotted names `lins.<k>.weight`: bias-free linear maps holding only their weight.
  auto lins = register_module("lins", std::make_shared<ModuleList<>>());
  for (int64_t i = 0; i < k; ++i) {
    Tensor w = Tensor::empty({out, in}, dtype);
    init::xavier_uniform_(w, gen);
    weights.push_back(lins->append(std::make_shared<Module>())->register_parameter("weight", w));
  }
  bias = register_parameter("bias", Tensor::zeros({out}, dtype));
}

Tensor ChebConv::forward(const Tensor& x) const {
  HF_CHECK(x.defined(), describe(), ": undefined input");
  HF_CHECK((x.dim() == 2 || x.dim() == 3) && x.size(-1) == in_channels && x.size(-2) == laplacian->rows(),
           describe(), ": input ", x.describe(), " must be [V, ", in_channels, "] or [B, V, ", in_channels,
           "] with V = ", laplacian->rows());
  if (K == 1) return linear(x, weights[0], bias);
  // All K terms in one pass (channels innermost), then one product with the K weights side by side [out, K in].
  const Tensor t = chebyshev_basis(laplacian, x, K);  // [(B,) V, K, in]
  Shape flat = x.shape();
  flat.back() = K * in_channels;
  return linear(reshape(t, flat), concat(weights, 1), bias);
}

std::string ChebConv::describe() const {
  std::ostringstream s;
  s << "ChebConv(" << in_channels << " -> " << out_channels << ", K=" << K << ", V=" << laplacian->rows() << ")";
  return s.str();
}

}  // namespace hf::mesh_vae
