// headforge eval superres: PSNR and SSIM of a super-resolution checkpoint on held-out maps against bicubic, and the
// largest tiled-untiled difference at a tile padding (issue 13; eval/superres_metrics.h).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "datasets/dataset/map_data.h"
#include "eval/superres_metrics.h"
#include "framework/core/error.h"

namespace hf::cli {

namespace {

struct EvalSuperresOptions {
  std::string weights, data, split = "test";
  int64_t tile = 8, tile_pad = 10;
  bool json = false;
};

void eval_superres(const EvalSuperresOptions& o) {
  const superres::LoadedSuperres net = superres::load_superres(o.weights);
  const bool synthetic = data::read_map_data(o.data, net.task.res, {}).synthetic;
  const eval::SuperresFigures f =
      eval::superres_figures(net, o.data, o.split == "train" ? 0 : 1, {.tile = o.tile, .pad = o.tile_pad});
  if (o.json) {
    nlohmann::ordered_json j;
    j["weights"] = o.weights;
    j["data"] = o.data;
    j["split"] = o.split;
    j["synthetic"] = synthetic;
    j["res"] = f.res;
    j["scale"] = f.scale;
    j["inputs"] = f.lo_from_dataset ? "dataset" : "degraded";
    j["tile"] = o.tile;
    j["tile_pad"] = o.tile_pad;
    j["max_seam"] = f.max_seam;
    for (const auto& s : f.maps)
      j["maps"][s.map] = {{"subjects", s.subjects},       {"psnr", s.psnr_sr},          {"ssim", s.ssim_sr},
                          {"psnr_bicubic", s.psnr_bicubic}, {"ssim_bicubic", s.ssim_bicubic}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("super-resolution x%lld to %lld^2 on the %s split (%s inputs%s):\n", static_cast<long long>(f.scale),
              static_cast<long long>(f.res), o.split.c_str(), f.lo_from_dataset ? "stored" : "degraded",
              synthetic ? ", SYNTHETIC" : "");
  for (const auto& s : f.maps)
    std::printf("  %-13s %3lld subjects  PSNR %6.2f dB (bicubic %6.2f)  SSIM %.4f (bicubic %.4f)\n", s.map.c_str(),
                static_cast<long long>(s.subjects), s.psnr_sr, s.psnr_bicubic, s.ssim_sr, s.ssim_bicubic);
  std::printf("  tiles of %lld with pad %lld: largest |tiled - untiled| %.3g\n", static_cast<long long>(o.tile),
              static_cast<long long>(o.tile_pad), f.max_seam);
}

}  // namespace

void register_eval_superres(CLI::App* eval) {
  auto o = std::make_shared<EvalSuperresOptions>();
  CLI::App* sub = eval->add_subcommand("superres", "Super-resolution: PSNR and SSIM on held-out maps against bicubic, "
                                                   "and the tile seams at a padding");
  sub->add_option("--weights", o->weights, "A superres checkpoint (trained on a dataset)")->required();
  sub->add_option("--data", o->data, "The prepared dataset, with maps at the checkpoint's res")->required();
  sub->add_option("--split", o->split, "Which split")->check(CLI::IsMember({"train", "test"}))->capture_default_str();
  sub->add_option("--tile", o->tile, "Tile side (input pixels) for the seam figure")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--tile-pad", o->tile_pad, "Tile padding for the seam figure (Real-ESRGAN's default 10)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_flag("--json", o->json, "Print JSON on stdout instead of text");
  sub->callback([o] { eval_superres(*o); });
}

}  // namespace hf::cli
