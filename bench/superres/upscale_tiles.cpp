// headforge-superres-bench: the time of `headforge maps upscale`'s network on the first N tiles of a random image,
// beside bench/superres_torch.py --max-tiles N (the same tiles: Real-ESRGAN's tile_process, row-major), for
// docs/performance.md (issue 13). A full 4096² RRDBNet output is ~35 TFLOP; timing a fixed number of tiles on
// both sides and extrapolating to all of them (labelled as such) keeps the comparison within minutes.
//   headforge-superres-bench --weights CKPT --size 1024 [--tile 128] [--pad 10] [--max-tiles N]
// Prints one JSON line: wall seconds (total and per tile), tiles run and total, the extrapolated wall time for
// all tiles when fewer ran, the peak RSS (VmHWM) and threads.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "framework/core/error.h"
#include "framework/core/threads.h"
#include "models/superres/superres_model.h"
#include "models/superres/tiled_upscale.h"

namespace {

double vm_hwm_mib() {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("The time of a superres network on the first N tiles of a random image (docs/performance.md)");
  std::string weights;
  int64_t size = 256, tile = 128, pad = 10, max_tiles = 0;
  app.add_option("--weights", weights, "A superres checkpoint (or converted Real-ESRGAN weights)")->required();
  app.add_option("--size", size, "Input side (the output is size x scale)")->check(CLI::PositiveNumber);
  app.add_option("--tile", tile, "Tile side in input pixels")->check(CLI::PositiveNumber);
  app.add_option("--pad", pad, "Real-ESRGAN's tile_pad")->check(CLI::NonNegativeNumber);
  app.add_option("--max-tiles", max_tiles, "Run only the first N tiles (0: all)")->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const hf::superres::LoadedSuperres net = hf::superres::load_superres(weights);
    hf::Generator gen(1);
    const hf::Tensor x = hf::Tensor::rand({1, net.G->in_channels(), size, size}, gen);
    const double rss_before = vm_hwm_mib();
    const auto t0 = std::chrono::steady_clock::now();
    const hf::Tensor y = hf::superres::tiled_upscale(*net.G, x, {.tile = tile, .pad = pad, .max_tiles = max_tiles});
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int64_t all = ((size + tile - 1) / tile) * ((size + tile - 1) / tile);
    const int64_t ran = max_tiles > 0 ? std::min(all, max_tiles) : all;
    std::printf("{\"net\":\"%s\",\"in\":%lld,\"out\":%lld,\"tile\":%lld,\"pad\":%lld,\"tiles_run\":%lld,"
                "\"tiles_total\":%lld,\"wall_s\":%.3f,\"s_per_tile\":%.3f,",
                net.spec.type.c_str(), static_cast<long long>(size), static_cast<long long>(y.size(2)),
                static_cast<long long>(tile), static_cast<long long>(pad), static_cast<long long>(ran),
                static_cast<long long>(all), wall, wall / static_cast<double>(ran));
    if (ran < all) std::printf("\"extrapolated_wall_s_all_tiles\":%.1f,", wall / static_cast<double>(ran) * all);
    std::printf("\"rss_peak_mib\":%.1f,\"rss_before_mib\":%.1f,\"threads\":%d}\n", vm_hwm_mib(), rss_before,
                hf::num_threads());
  } catch (const std::exception& e) {
    std::cerr << "headforge-superres-bench: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
