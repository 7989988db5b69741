// A head folder as OBJ + MTL + textures in one folder, for tools without glTF: head.obj (the head folder's mesh, cm
// as mesh.obj, `mtllib head.mtl`), head.mtl (map_Kd C, map_Ks S, norm and map_Bump N; Pm 0, Pr 0.5 for importers
// that read the PBR extension) and the map files copied as they are (reflectance_C.png, specular_S.png,
// normal_N.png); ATTRIBUTION.txt with head.yaml's attribution when there is one. Built in a hidden folder beside
// `out_dir` and renamed into place: a failed export leaves nothing. An existing `out_dir` is replaced only when it
// is empty or an earlier export (holds head.obj); anything else is an error.
#pragma once
#include <filesystem>

namespace hf::render {

void write_head_obj(const std::filesystem::path& head_dir, const std::filesystem::path& out_dir);

}  // namespace hf::render
