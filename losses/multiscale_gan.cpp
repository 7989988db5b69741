// SPADE's hinge / LSGAN terms (spec §4.3; NVlabs/SPADE models/networks/loss.py GANLoss).
#include "losses/multiscale_gan.h"

#include <functional>

#include "framework/core/error.h"
#include "framework/ops/activation.h"
#include "framework/ops/arith.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/reduce.h"

namespace hf::losses {

GanMode parse_gan_mode(const std::string& name) {
  if (name == "hinge") return GanMode::hinge;
  if (name == "ls") return GanMode::ls;
  HF_FAIL("GAN loss: mode must be hinge or ls, got '", name, "'");
}

Tensor d_real_loss(const Tensor& x, GanMode mode) {
  return mode == GanMode::hinge ? mean(relu(1.0 - x)) : mean(square(x - 1.0));
}

Tensor d_fake_loss(const Tensor& x, GanMode mode) {
  return mode == GanMode::hinge ? mean(relu(x + 1.0)) : mean(square(x));
}

Tensor g_loss(const Tensor& x, GanMode mode) { return mode == GanMode::hinge ? -mean(x) : mean(square(x - 1.0)); }

namespace {

Tensor scale_mean(const std::vector<Tensor>& logits, GanMode mode, Tensor (*term)(const Tensor&, GanMode)) {
  HF_CHECK(!logits.empty(), "GAN loss: no discriminator outputs");
  Tensor total = term(logits[0], mode);
  for (size_t i = 1; i < logits.size(); ++i) total = total + term(logits[i], mode);
  return total / static_cast<double>(logits.size());
}

}  // namespace

Tensor d_real_loss(const std::vector<Tensor>& l, GanMode m) {
  return scale_mean(l, m, static_cast<Tensor (*)(const Tensor&, GanMode)>(&d_real_loss));
}
Tensor d_fake_loss(const std::vector<Tensor>& l, GanMode m) {
  return scale_mean(l, m, static_cast<Tensor (*)(const Tensor&, GanMode)>(&d_fake_loss));
}
Tensor g_loss(const std::vector<Tensor>& l, GanMode m) {
  return scale_mean(l, m, static_cast<Tensor (*)(const Tensor&, GanMode)>(&g_loss));
}

}  // namespace hf::losses
