// Spectral normalisation (Miyato et al. 2018; torch.nn.utils.spectral_norm, as SPADE's discriminator uses it):
// W / sigma(W) with sigma estimated by power iteration on W reshaped to [out, -1], the vectors u and v kept as
// buffers so one iteration per training forward suffices. u and v are constants in backprop (as torch).
#pragma once
#include <cstdint>

#include "framework/core/rng.h"
#include "framework/core/tensor.h"
#include "framework/nn/module.h"

namespace hf {

class SpectralNorm {
 public:
  // Registers on `owner` the buffers "<name>_u" [out] and "<name>_v" [numel / out], unit vectors drawn from N(0, 1)
  // (torch's initial u and v); `weight` is the owner's parameter "<name>_orig" (the caller registers it).
  SpectralNorm(Module& owner, const std::string& name, const Tensor& weight, Generator& gen, double eps = 1e-12);

  // weight / sigma with sigma = u . (W v). training: first `iterations` power iterations update u and v in place
  // (v = normalize(W^T u), u = normalize(W v)); eval: the stored u and v are used as they are.
  Tensor normalise(const Tensor& weight, bool training, int iterations = 1) const;
  // sigma of `weight` with the current u and v (no update; a constant).
  double sigma(const Tensor& weight) const;

  Tensor u, v;
  double eps;
};

}  // namespace hf
