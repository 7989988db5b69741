// The `stylegan2` model type's options (paper §3.2; spec §3.2-3.4, §3.8; stylegan2-ada-pytorch train.py and
// training/networks.py defaults), declared once: the `model:` schema, reading and the checkpoint record (arch.*).
#pragma once
#include <cstdint>
#include <string>

#include "framework/io/config/options.h"

namespace hf::stylegan2 {

inline constexpr const char* kModelType = "stylegan2";

struct StyleGan2Options {
  std::string conditioning = "zg";  // zg: G's mapping and the Ds' projection take z_g; none: no z_g input exists
  int64_t z_dim = 512;              // z_t
  int64_t w_dim = 512;
  int64_t mapping_layers = 8;
  int64_t d_mapping_layers = 8;  // each D's conditioning mapping
  double mapping_lr_multiplier = 0.01;
  int64_t channel_base = 32768;
  int64_t channel_max = 512;
  int64_t mbstd_group = 4;
  double w_avg_beta = 0.995;

  bool conditioned() const { return conditioning == "zg"; }
};

const OptionList<StyleGan2Options>& stylegan2_options();

}  // namespace hf::stylegan2
