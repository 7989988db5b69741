// The adversarial terms of the translators (paper §3.3: "adversarial ... loss"; spec §4.3-4.4): SPADE's GANLoss
// (NVlabs/SPADE models/networks/loss.py) in its hinge and least-squares modes, each averaged over the scales of a
// multi-scale discriminator (the last output of each scale is its patch logits).
#pragma once
#include <string>
#include <vector>

#include "framework/core/tensor.h"

namespace hf::losses {

enum class GanMode { hinge, ls };
// "hinge" or "ls"; anything else is an error naming the value.
GanMode parse_gan_mode(const std::string& name);

// Discriminator on real logits: hinge mean(relu(1 - x)), ls mean((x - 1)^2).
Tensor d_real_loss(const Tensor& logits, GanMode mode);
// Discriminator on fake logits: hinge mean(relu(1 + x)), ls mean(x^2).
Tensor d_fake_loss(const Tensor& logits, GanMode mode);
// Generator on fake logits: hinge -mean(x), ls mean((x - 1)^2).
Tensor g_loss(const Tensor& logits, GanMode mode);

// The same terms over a multi-scale output (logits[scale]), averaged over the scales.
Tensor d_real_loss(const std::vector<Tensor>& logits, GanMode mode);
Tensor d_fake_loss(const std::vector<Tensor>& logits, GanMode mode);
Tensor g_loss(const std::vector<Tensor>& logits, GanMode mode);

}  // namespace hf::losses
