// headforge export DIR --format gltf|obj --out PATH: a head folder for artists. gltf: one .glb (render/export_gltf.h:
// PBR material with C, N and S through KHR_materials_specular, metres, textures embedded); obj: a folder of head.obj,
// head.mtl and the maps (render/export_obj.h, cm as the head folder). Written to a temp name and renamed: a failed
// export leaves nothing. Not a head, a missing or wrong-shaped map: exit 1 naming it; a bad option: exit 2.
#include <iostream>
#include <memory>
#include <string>

#include "experiments/cli/verbs.h"
#include "render/export_gltf.h"
#include "render/export_obj.h"

namespace hf::cli {

namespace {

struct ExportOptions {
  std::string dir, format, out;
};

}  // namespace

void register_export(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand("export", "Export a head folder for artists: glTF 2.0 binary or OBJ + MTL + maps");
  sub->add_option("dir", o->dir, "The head folder (mesh.obj, maps/reflectance_C.png, maps/specular_S.png, "
                                 "maps/normal_N.png, head.yaml)")->required();
  sub->add_option("--format", o->format, "gltf: one .glb file; obj: a folder of head.obj, head.mtl and the maps")
      ->required()->check(CLI::IsMember({"gltf", "obj"}));
  sub->add_option("--out", o->out, "gltf: the .glb file; obj: the output folder")->required();
  sub->callback([o] {
    if (o->format == "gltf")
      render::write_head_glb(o->dir, o->out);
    else
      render::write_head_obj(o->dir, o->out);
    std::cout << o->out << "\n";
  });
}

}  // namespace hf::cli
