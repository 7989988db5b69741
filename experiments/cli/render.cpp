// headforge render DIR --out PNG: a head folder drawn with its maps (render/head_render.h): tangent-space normal
// mapping from N, diffuse from C, a Blinn-Phong lobe weighted by S, a light preset; one view, or with --turntable N
// one strip of N views side by side (yaw 360 k / N from the front). Not a head, a missing or wrong-shaped map: exit 1
// naming it; a bad option: exit 2.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "experiments/cli/verbs.h"
#include "render/head_render.h"

namespace hf::cli {

namespace {

struct RenderCliOptions {
  std::string dir, out;
  render::HeadRenderOptions render;
  std::vector<int64_t> size;
};

}  // namespace

void register_render(CLI::App& app) {
  auto o = std::make_shared<RenderCliOptions>();
  CLI::App* sub = app.add_subcommand("render", "Render a head folder with its maps (C, S, N) under a light preset");
  sub->add_option("dir", o->dir, "The head folder (mesh.obj, maps/reflectance_C.png, maps/specular_S.png, "
                                 "maps/normal_N.png)")->required();
  sub->add_option("--out", o->out, "Output PNG (8-bit sRGB)")->required();
  const std::vector<std::string> views(std::begin(render::kHeadViews), std::end(render::kHeadViews));
  const std::vector<std::string> lights(std::begin(render::kLightPresets), std::end(render::kLightPresets));
  sub->add_option("--view", o->render.view, "Camera: front, three-quarter, profile or back")
      ->check(CLI::IsMember(views))->capture_default_str();
  sub->add_option("--turntable", o->render.turntable,
                  "N views around the head (yaw 360 k / N from the front), side by side in one PNG strip")
      ->check(CLI::Range(int64_t{1}, int64_t{72}));
  sub->add_option("--size", o->size, "Width and height of one view in pixels (default 512 512)")
      ->expected(2)->check(CLI::Range(int64_t{8}, int64_t{8192}));
  sub->add_option("--light", o->render.light, "Light preset: studio, rim or overcast")
      ->check(CLI::IsMember(lights))->capture_default_str();
  sub->callback([o] {
    if (o->size.size() == 2) {
      o->render.width = o->size[0];
      o->render.height = o->size[1];
    }
    render::write_head_render(o->dir, o->out, o->render);
    std::cout << o->out << "\n";
  });
}

}  // namespace hf::cli
