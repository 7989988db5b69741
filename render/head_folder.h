// A head folder (design §4, what `generate` writes): DIR/mesh.obj (template topology with per-corner UVs, cm),
// DIR/maps/reflectance_C.png (sRGB colour), maps/specular_S.png (1 channel, linear), maps/normal_N.png (tangent-space
// normals as (n + 1) / 2, OpenGL convention), the other maps, and DIR/head.yaml (may hold `attribution: "..."` for a
// real CC BY scan). What `render` and `export` read of it. A folder without mesh.obj or maps/reflectance_C.png is not
// a head; S and N are optional (a render without S has no highlights, without N the mesh's own normals).
#pragma once
#include <filesystem>
#include <string>

#include "framework/io/mesh/mesh.h"
#include "render/textured.h"

namespace hf::render {

struct HeadFolder {
  std::filesystem::path dir;
  io::TriMesh mesh;                     // mesh.obj, with UVs
  std::filesystem::path reflectance;    // maps/reflectance_C.png
  std::filesystem::path specular;       // maps/specular_S.png, empty when absent
  std::filesystem::path normal;         // maps/normal_N.png, empty when absent
  std::string attribution;              // head.yaml's attribution, "" when none
};

// Checks that `dir` is a head (errors: "<dir> is not a head folder: no mesh.obj" / "no maps/reflectance_C.png"),
// reads its mesh (which must have UVs) and head.yaml's attribution (a malformed head.yaml, or an attribution that is
// not a string, is an error naming the file).
HeadFolder open_head_folder(const std::filesystem::path& dir);

// The maps the renderer uses: C decoded to linear RGB, S (1 channel) and N (RGB) as stored. Each must be square
// (UV space is); the error names the file and the size found.
SurfaceMaps read_surface_maps(const HeadFolder& head);

}  // namespace hf::render
