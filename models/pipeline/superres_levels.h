// The pipeline's super-resolution chain (paper §3.5, spec §7.3: 256 -> 1024 -> 4096): its SR networks grouped into
// levels by the resolution each was trained to (ascending). Level k writes the maps at O_k = O_{k-1} x the largest
// scale of its networks, O_0 being G's resolution (the paper's 256 x 4 = 1024, x 4 = 4096), and each network of the
// level takes its maps at O_k / its own scale (the paper's x2 network takes G_C's 512² C). The trained resolution
// only orders the levels: the small pipeline trains its x4 networks on 16² -> 64² pairs of its 64² dataset and runs
// them 64² -> 256². Every level upscales C, S and the displacement, each by exactly one of its networks (N is
// recomputed from the displacement, never upscaled; M, H and A stay at G's resolution).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hf::pipeline {

// The maps the SR chain brings to the texture resolution.
const std::vector<std::string>& superres_map_names();

// One SR network as its config or checkpoint describes it.
struct SuperresNetwork {
  std::string name;               // the stage's name in the pipeline
  std::vector<std::string> maps;  // the maps it was trained on
  int64_t res = 0, scale = 0;     // its training target resolution and its scale
};

struct SuperresLevel {
  int64_t res = 0;                 // O_k, the level's output resolution
  std::vector<size_t> networks;    // indices into the networks given, in their order
  // The network of this level that takes `map` (an index into the networks given); every level has one for each of
  // superres_map_names().
  size_t network_for(const std::vector<SuperresNetwork>& networks, const std::string& map) const;
};

// The levels, ascending. hf::Error naming `where` and the stage: a level without a network for C, S or the
// displacement or with two for one of them, a level resolution not above `base_res` (the translators' output) or not
// a multiple of a network's scale. No networks: no levels.
std::vector<SuperresLevel> superres_levels(int64_t res_G, int64_t base_res, const std::vector<SuperresNetwork>& networks,
                                           const std::string& where);

}  // namespace hf::pipeline
