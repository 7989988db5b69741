#include "render/head_folder.h"

#include <yaml-cpp/yaml.h>

#include "framework/core/error.h"
#include "framework/io/image/image.h"

namespace hf::render {

namespace fs = std::filesystem;

HeadFolder open_head_folder(const fs::path& dir) {
  HF_CHECK(fs::is_directory(dir), dir.string(), " is not a head folder: no such folder");
  HeadFolder head;
  head.dir = dir;
  const fs::path mesh = dir / "mesh.obj";
  head.reflectance = dir / "maps" / "reflectance_C.png";
  HF_CHECK(fs::is_regular_file(mesh), dir.string(), " is not a head folder: no mesh.obj");
  HF_CHECK(fs::is_regular_file(head.reflectance), dir.string(), " is not a head folder: no maps/reflectance_C.png");
  if (fs::is_regular_file(dir / "maps" / "specular_S.png")) head.specular = dir / "maps" / "specular_S.png";
  if (fs::is_regular_file(dir / "maps" / "normal_N.png")) head.normal = dir / "maps" / "normal_N.png";
  head.mesh = io::read_mesh(mesh);
  HF_CHECK(head.mesh.has_uvs(), mesh.string(), ": the mesh has no UVs (a head's mesh has per-corner UVs)");
  const fs::path yaml = dir / "head.yaml";
  if (fs::exists(yaml)) {
    YAML::Node doc;
    try {
      doc = YAML::LoadFile(yaml.string());
    } catch (const YAML::Exception& e) {
      HF_FAIL(yaml.string(), ": not valid YAML (", e.what(), ")");
    }
    HF_CHECK(doc.IsMap() || doc.IsNull(), yaml.string(), ": expected a mapping of keys");
    if (doc.IsMap() && doc["attribution"]) {
      const YAML::Node a = doc["attribution"];
      HF_CHECK(a.IsScalar(), yaml.string(), ": attribution should be a string, line ", a.Mark().line + 1);
      head.attribution = a.as<std::string>();
    }
  }
  return head;
}

SurfaceMaps read_surface_maps(const HeadFolder& head) {
  const auto read = [](const fs::path& file, int64_t channels, io::ColorEncoding stored, io::ColorEncoding wanted) {
    io::ImageReadOptions o;
    o.channels = channels;
    o.aspect = 1.0;  // UV space is square
    o.file = stored;
    o.tensor = wanted;
    return io::read_image(file, o);
  };
  SurfaceMaps maps;
  maps.reflectance = read(head.reflectance, 3, io::ColorEncoding::srgb, io::ColorEncoding::linear);
  if (!head.specular.empty()) maps.specular = read(head.specular, 1, io::ColorEncoding::linear, io::ColorEncoding::linear);
  if (!head.normal.empty()) maps.normal = read(head.normal, 3, io::ColorEncoding::linear, io::ColorEncoding::linear);
  return maps;
}

}  // namespace hf::render
