// MappingNetwork (paper §3.2; stylegan2-ada-pytorch training/networks.py MappingNetwork.forward).
#include "models/stylegan2/mapping_network.h"

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/ops/ops.h"
#include "models/stylegan2/bias_act.h"

namespace hf::stylegan2 {

MappingNetwork::MappingNetwork(const MappingOptions& opt, Generator& gen, DType dtype) : options(opt) {
  HF_CHECK(opt.z_dim + opt.c_dim > 0 && opt.w_dim > 0 && opt.num_layers >= 1, "MappingNetwork: z_dim ", opt.z_dim,
           ", c_dim ", opt.c_dim, ", w_dim ", opt.w_dim, ", layers ", opt.num_layers,
           " (needs an input, a width and a layer)");
  const int64_t embed_features = opt.c_dim > 0 ? opt.w_dim : 0;
  if (opt.c_dim > 0)
    embed = register_module("embed", std::make_shared<FullyConnectedLayer>(opt.c_dim, opt.w_dim, Activation::linear,
                                                                          gen, EqualizedLinearOptions{}, dtype));
  for (int64_t i = 0; i < opt.num_layers; ++i) {
    const int64_t in = i == 0 ? opt.z_dim + embed_features : opt.w_dim;
    fcs.push_back(register_module(
        "fc" + std::to_string(i),
        std::make_shared<FullyConnectedLayer>(in, opt.w_dim, Activation::lrelu, gen,
                                              EqualizedLinearOptions{.lr_multiplier = opt.lr_multiplier}, dtype)));
  }
  if (opt.track_w_avg) w_avg = register_buffer("w_avg", Tensor::zeros({opt.w_dim}, dtype));
}

Tensor MappingNetwork::forward(const Tensor& z, const Tensor& c, double psi, bool update_w_avg) {
  Tensor x;
  if (options.z_dim > 0) {
    check_shape(z, {-1, options.z_dim}, "MappingNetwork (z)");
    x = normalize_2nd_moment(z);
  }
  if (options.c_dim > 0) {
    check_shape(c, {-1, options.c_dim}, "MappingNetwork (c)");
    const Tensor y = normalize_2nd_moment(embed->forward(c));
    x = x.defined() ? concat({x, y}, 1) : y;
  }
  for (const auto& fc : fcs) x = fc->forward(x);
  if (update_w_avg && w_avg.defined()) {
    NoGradGuard no_grad;
    const Tensor m = mean(x.detach(), {0});
    w_avg.copy_(m + (w_avg - m) * options.w_avg_beta);
  }
  if (options.num_ws > 0) {
    const int64_t N = x.size(0);
    x = expand(unsqueeze(x, 1), {N, options.num_ws, options.w_dim});
  }
  if (psi != 1.0) {
    HF_CHECK(w_avg.defined(), "MappingNetwork: truncation needs w_avg");
    x = w_avg + (x - w_avg) * psi;
  }
  return x;
}

}  // namespace hf::stylegan2
