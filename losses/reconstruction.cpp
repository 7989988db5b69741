// L1 and L2 reconstruction losses (torch.nn.functional.l1_loss / mse_loss, reduction "mean").
#include "losses/reconstruction.h"

#include "framework/core/error.h"
#include "framework/ops/arith.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/reduce.h"

namespace hf::losses {

namespace {
void check_pair(const char* loss, const Tensor& p, const Tensor& t) {
  HF_CHECK(p.defined() && t.defined(), loss, ": undefined prediction or target");
  // Silent broadcasting would average the wrong pairs.
  HF_CHECK(p.shape() == t.shape(), loss, ": prediction ", p.describe(), " and target ", t.describe(),
           " must have the same shape");
  HF_CHECK(p.numel() > 0, loss, ": empty prediction ", p.describe());
}
}  // namespace

Tensor l1_loss(const Tensor& prediction, const Tensor& target) {
  check_pair("l1_loss", prediction, target);
  return mean(abs(prediction - target));
}

Tensor l2_loss(const Tensor& prediction, const Tensor& target) {
  check_pair("l2_loss", prediction, target);
  return mean(square(prediction - target));
}

}  // namespace hf::losses
