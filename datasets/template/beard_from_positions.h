// A beard mask for a template that has none (an imported real scan: `import` gives no lips, eyes, brows or beard
// masks), from 3D positions relative to the nose tip as `eval skin-statistics` places its regions on such a scan
// (datasets/skin/skin_statistics.h): what an artist would paint to erase a beard with `edit --erase-mask`.
#pragma once
#include <cstdint>

#include "framework/core/tensor.h"
#include "framework/io/mesh/mesh.h"

namespace hf::data {

// uint8 [R, R] 0/1 (row 0 = v = 1 as every map). Positions in cm, +y up, the face along +z; the nose tip is the most
// forward vertex. The beard: below the nose base (dy < -1.2 cm) down to 11 cm below the tip (chin, jaw and the
// throat under them), within 6.5 cm of the midline, no more than 9 cm behind the tip, the lips (|dx| < 2, dy in
// (-3.4, -1.7), typical adult proportions fitted on the Lee Perry-Smith scan) left out. Vertex labels are
// interpolated over the UV atlas and thresholded at 0.5.
Tensor beard_mask_from_positions(const io::TriMesh& mesh, int64_t res);

}  // namespace hf::data
