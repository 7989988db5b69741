// `generate --uv-baseline CKPT`: heads of the UV-space StyleGAN2 baseline (paper Table 1 "Baseline"; spec §8), one
// pass of G_ema per head: DIR/mesh.obj (the template's topology and UVs, the vertices read off the position map),
// DIR/maps/reflectance_C.png (16-bit sRGB, G's resolution), DIR/head.yaml (source uv_baseline, seed, stream, no
// pipeline), DIR/uv_baseline.yaml (the checkpoint, its parameter hash, the template hash, truncation and z) and with
// preview DIR/preview.png as `headforge render DIR` draws it. Head i uses random stream (seed, i).
#pragma once
#include <cstdint>
#include <filesystem>

namespace hf::cli {

struct UvBaselineGenerate {
  std::filesystem::path checkpoint, out;
  uint64_t seed = 0;
  int64_t count = 1;
  bool count_given = false;  // --count: DIR/0000 ... DIR/<N-1>; otherwise DIR itself
  double truncation = 1.0;   // psi of G's w (1: none)
  bool preview = false;
};

void generate_uv_baseline_heads(const UvBaselineGenerate& o);

}  // namespace hf::cli
