#include "render/export_obj.h"

#include <unistd.h>

#include <sstream>
#include <string>

#include "framework/core/error.h"
#include "framework/io/mesh/mesh.h"
#include "framework/train/run_dir.h"
#include "render/head_folder.h"

namespace hf::render {

namespace fs = std::filesystem;

void write_head_obj(const fs::path& head_dir, const fs::path& out_dir) {
  const HeadFolder head = open_head_folder(head_dir);
  read_surface_maps(head);  // the same checks as render and glTF: every map readable, square, of its channel count
  fs::path target = fs::absolute(out_dir).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();  // "out/"
  const fs::path parent = target.parent_path();
  HF_CHECK(fs::is_directory(parent), "export: cannot write ", out_dir.string(), ": no folder ", parent.string());
  if (fs::exists(target)) {
    HF_CHECK(fs::is_directory(target) && (fs::is_empty(target) || fs::exists(target / "head.obj")), "export: ",
             out_dir.string(), " exists and is not an earlier OBJ export (no head.obj): not replacing it");
  }
  const std::string tag = std::to_string(::getpid());
  const fs::path stage = parent / ("." + target.filename().string() + ".tmp-" + tag);
  const fs::path old = parent / ("." + target.filename().string() + ".old-" + tag);
  struct Cleanup {
    fs::path p;
    bool keep = false;
    ~Cleanup() {
      std::error_code ec;
      if (!keep) fs::remove_all(p, ec);
    }
  } cleanup{stage};
  fs::remove_all(stage);
  fs::create_directory(stage);

  std::ostringstream mtl;
  mtl << "# headforge export of " << head_dir.string() << "\n";
  if (!head.attribution.empty()) mtl << "# " << head.attribution << "\n";
  mtl << "newmtl material\nKa 0 0 0\nKd 1 1 1\nKs 1 1 1\nNs 48\nillum 2\nPm 0\nPr 0.5\nmap_Kd reflectance_C.png\n";
  fs::copy_file(head.reflectance, stage / "reflectance_C.png");
  if (!head.specular.empty()) {
    mtl << "map_Ks specular_S.png\n";
    fs::copy_file(head.specular, stage / "specular_S.png");
  }
  if (!head.normal.empty()) {
    mtl << "norm normal_N.png\nmap_Bump -bm 1 normal_N.png\n";
    fs::copy_file(head.normal, stage / "normal_N.png");
  }
  train::write_file_atomic(stage / "head.mtl", mtl.str());
  if (!head.attribution.empty()) train::write_file_atomic(stage / "ATTRIBUTION.txt", head.attribution + "\n");
  io::write_obj(stage / "head.obj", head.mesh, "head.mtl");

  // Swap in: the earlier export moves aside, the new folder takes its name, the earlier one goes.
  std::error_code ec;
  if (fs::exists(target)) {
    fs::rename(target, old, ec);
    HF_CHECK(!ec, "export: cannot move the earlier ", out_dir.string(), " aside (", ec.message(), ")");
  }
  fs::rename(stage, target, ec);
  if (ec) {
    std::error_code ignore;
    if (fs::exists(old)) fs::rename(old, target, ignore);
    HF_FAIL("export: cannot rename ", stage.string(), " to ", out_dir.string(), " (", ec.message(), ")");
  }
  cleanup.keep = true;
  fs::remove_all(old, ec);
}

}  // namespace hf::render
