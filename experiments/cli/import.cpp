// headforge import --mesh M --C IMG --S IMG --N IMG [--displacement IMG] [--scale S] [--attribution TEXT]
//                  [--id ID] [--name NAME] --out DIR
// One real scan's loose files -> a one-subject scan set (issue 5); the work is datasets/scan_set/import_scan.h.
#include <array>
#include <iostream>
#include <memory>
#include <string>

#include "datasets/scan_set/import_scan.h"
#include "experiments/cli/verbs.h"

namespace hf::cli {

void register_import(CLI::App& app) {
  auto o = std::make_shared<data::ImportOptions>();
  auto paths = std::make_shared<std::array<std::string, 6>>();  // mesh C S N displacement out
  CLI::App* sub = app.add_subcommand(
      "import", "Loose files of one real scan (mesh + maps) -> a one-subject scan set whose template is the scan's own mesh");
  sub->add_option("--mesh", (*paths)[0], "The scan's mesh: OBJ or PLY with UVs in [0, 1] (seams are welded)");
  sub->add_option("--C", (*paths)[1], "Reflectance (colour) map, sRGB; square");
  sub->add_option("--S", (*paths)[2], "Specular map (1 or 3 channels); square; required");
  sub->add_option("--N", (*paths)[3], "Tangent-space normal map, (n + 1) / 2 per channel; square; required");
  sub->add_option("--displacement", (*paths)[4], "Displacement map (1 or 3 channels); square");
  sub->add_option("--scale", o->scale,
                  "Factor from the mesh's units to cm; required when the mesh is not in cm (a head spans 10-100 cm)");
  sub->add_option("--attribution", o->attribution, "Licence/credit text of the scan; travels into the manifest");
  sub->add_option("--id", o->id, "Subject id (default: the template name)");
  sub->add_option("--name", o->name, "Template and scan-set name (default: the mesh file's stem)");
  sub->add_option("--out", (*paths)[5], "The scan-set folder to create (must not exist)");
  sub->callback([o, paths] {
    o->mesh = (*paths)[0], o->C = (*paths)[1], o->S = (*paths)[2], o->N = (*paths)[3];
    o->displacement = (*paths)[4], o->out = (*paths)[5];
    const data::ImportResult r = data::import_scan(*o);
    std::cout << "imported " << o->mesh.string() << " -> " << o->out.string() << ": " << r.file_vertices
              << " vertices welded to " << r.welded_vertices << ", " << r.triangles << " triangles, scale " << r.scale
              << " to cm; UV overlap " << r.uv_overlap_texels << " of " << r.mask_res << "x" << r.mask_res
              << " texels\n";
  });
}

}  // namespace hf::cli
