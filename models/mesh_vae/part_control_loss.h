// The part-control (disentangling) loss L_ctrl of Aliari et al. 2023 (src/utils/train_eval.py; spec §2.2): for each
// part p, replace block p of a detached copy of z with U(-range, range), decode, copy the original (detached) output
// into part p's vertices and take the L1 (mean) to the original output; the terms are summed over the parts. Only
// the decoder receives gradients: it is pushed to keep every other part still when one part's latent changes.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "framework/core/rng.h"
#include "framework/core/tensor.h"
#include "models/mesh_vae/part_vae.h"

namespace hf::mesh_vae {

using Decoder = std::function<Tensor(const Tensor&)>;  // z [B, P * d] -> [B, V, 3]

// z: [B, P * d] (the encoder's sample; detached here), decoded: decode(z) [B, V, 3]; part_vertices[p]: the vertices
// of part p (P lists); the replacement values come from gen.
Tensor part_control_loss(const Decoder& decode, const Tensor& z, const Tensor& decoded,
                         const std::vector<std::vector<int64_t>>& part_vertices, int64_t part_latent, Generator& gen,
                         double range = 10.0);

// With vae's decoder and its parts' vertices (or `part_vertices` when not empty: the template's part labels).
Tensor part_control_loss(const PartVae& vae, const Tensor& z, const Tensor& decoded, Generator& gen,
                         const std::vector<std::vector<int64_t>>& part_vertices = {}, double range = 10.0);

}  // namespace hf::mesh_vae
