// libFuzzer target: the mesh-loading path (OpenMesh's OBJ/PLY readers behind read_mesh, then validate_mesh and the
// tensors the networks take). Input: byte 0 picks the format (even: OBJ, odd: PLY), the rest is the file. Every
// outcome must be a mesh or an hf::Error; anything else is a finding.
#include "framework/core/error.h"
#include "framework/io/mesh/mesh.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const auto file = hf::fuzz::write_input(data[0] % 2 ? "m.ply" : "m.obj", data + 1, size - 1);
  try {
    const hf::io::TriMesh m = hf::io::read_mesh(file);
    hf::io::validate_mesh(m);
    (void)hf::io::positions_tensor(m);
    (void)hf::io::faces_tensor(m);
    if (m.has_uvs()) (void)hf::io::face_uvs_tensor(m);
  } catch (const hf::Error&) {
  }
  return 0;
}
