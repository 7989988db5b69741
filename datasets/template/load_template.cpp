// The template named by a command-line spec (issue 5): ICT-FaceKit folder or scan-set folder.
#include "datasets/template/load_template.h"

#include <filesystem>

#include "datasets/scan_set/scan_set.h"
#include "datasets/template/ict_template.h"
#include "framework/core/error.h"

namespace hf::data {

namespace fs = std::filesystem;

HeadTemplate load_template(const std::string& spec, int64_t mask_res) {
  const fs::path dir(spec);
  std::error_code ec;
  HF_CHECK(fs::is_directory(dir, ec), "template '", spec, "': expected 'builtin', an ICT-FaceKit folder or a scan-set ",
           "folder (with manifest.yaml); there is no folder '", spec, "'");
  if (fs::is_regular_file(dir / "manifest.yaml", ec)) return read_scan_set(dir).tmpl;
  if (is_ict_facekit_folder(dir)) return ict_facekit_template(dir, mask_res);
  HF_FAIL("template '", spec, "': the folder has neither manifest.yaml (a scan set) nor ICT-FaceKit's files ",
          "(head_neutral.obj + identity_offsets_head_f32.npy + vertex_indices.json, or generic_neutral_mesh.obj + ",
          "vertex_indices.json)");
}

}  // namespace hf::data
