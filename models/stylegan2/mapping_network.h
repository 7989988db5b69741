// StyleGAN2's mapping network (paper §3.2: [z_g, z_t] -> w; spec §3.2; stylegan2-ada-pytorch training/networks.py
// MappingNetwork): z normalised, the label c (here z_g) embedded and normalised, concatenated, then FC layers with
// lrelu and lr multiplier 0.01; w_avg tracked for truncation. D's conditioning mapping is the same network with
// z_dim 0 and no w_avg (spec §3.4).
#pragma once
#include <cstdint>
#include <memory>

#include "framework/core/rng.h"
#include "framework/nn/module.h"
#include "framework/nn/module_list.h"
#include "models/stylegan2/fully_connected.h"

namespace hf::stylegan2 {

struct MappingOptions {
  int64_t z_dim = 0, c_dim = 0, w_dim = 0;
  int64_t num_ws = 0;          // 0: return [N, w_dim] (D's mapping), else [N, num_ws, w_dim]
  int64_t num_layers = 8;
  double lr_multiplier = 0.01;
  bool track_w_avg = true;     // w_avg buffer, beta below
  double w_avg_beta = 0.995;
};

class MappingNetwork : public Module {
 public:
  // Children: embed (c_dim > 0 only: without a label it does not exist), fc0 ... fc<num_layers-1>; buffer w_avg.
  MappingNetwork(const MappingOptions& opt, Generator& gen, DType dtype = DType::f32);

  // z [N, z_dim] (undefined when z_dim 0), c [N, c_dim] (undefined when c_dim 0). update_w_avg: w_avg <-
  // lerp(mean w, w_avg, beta) (training). psi != 1: w_avg + psi (w - w_avg) on every w.
  Tensor forward(const Tensor& z, const Tensor& c, double psi = 1.0, bool update_w_avg = false);

  MappingOptions options;
  std::shared_ptr<FullyConnectedLayer> embed;  // null without a label
  std::vector<std::shared_ptr<FullyConnectedLayer>> fcs;
  Tensor w_avg;  // [w_dim], undefined without tracking
};

}  // namespace hf::stylegan2
