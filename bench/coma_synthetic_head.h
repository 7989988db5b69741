// The synthetic head of ../shared/bench/torch_ref/bench_coma.py, built the way the script builds it, so that
// ComaStep runs on exactly the reference's shapes: an icosphere subdivided 5 times (10242 vertices) cut to the
// 5023 vertices of largest y, then 4 levels of x4 coarsening by farthest-point cluster centres (D: cluster averaging,
// U: 3-nearest-centre inverse-distance interpolation, coarse edges: clusters joined by a fine edge) and the
// COMA-scaled Laplacian L~ = -D^-1/2 A D^-1/2 of every level. numpy's float32 arithmetic and its (unstable)
// introsort argsort are followed, since their tie-breaking decides which vertices are kept and joined.
#pragma once
#include <cstdint>
#include <vector>

#include "framework/ops/sparse.h"

namespace hf::bench {

struct SyntheticHead {
  std::vector<float> positions;              // [5023 * 3] level-0 vertices
  std::vector<int64_t> num_vertices;         // [5] 5023, 1256, 314, 79, 20
  std::vector<SparseMatrixPtr> laplacians;   // [5] V_l x V_l
  std::vector<SparseMatrixPtr> down, up;     // [4] V_{l+1} x V_l and V_l x V_{l+1}
};

SyntheticHead synthetic_head();

}  // namespace hf::bench
