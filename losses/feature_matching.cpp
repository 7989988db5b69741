// Feature matching (spec §4.3; SPADE compute_generator_loss, GAN_Feat).
#include "losses/feature_matching.h"

#include "framework/core/error.h"
#include "framework/ops/arith.h"
#include "losses/reconstruction.h"

namespace hf::losses {

Tensor feature_matching_loss(const std::vector<std::vector<Tensor>>& fake,
                             const std::vector<std::vector<Tensor>>& real) {
  HF_CHECK(!fake.empty() && fake.size() == real.size(), "feature matching: ", fake.size(), " fake scales against ",
           real.size(), " real ones");
  Tensor total;
  for (size_t s = 0; s < fake.size(); ++s) {
    HF_CHECK(fake[s].size() == real[s].size() && fake[s].size() >= 2, "feature matching: scale ", s, " has ",
             fake[s].size(), " fake and ", real[s].size(), " real outputs (at least one feature and the logits)");
    for (size_t j = 0; j + 1 < fake[s].size(); ++j) {
      const Tensor term = l1_loss(fake[s][j], real[s][j].detach());
      total = total.defined() ? total + term : term;
    }
  }
  return total / static_cast<double>(fake.size());
}

}  // namespace hf::losses
