// The preview of a head (demo, generate --preview): the untextured mesh, front and three-quarter views side by side,
// framed from its own bounding box so any template's units and frame work.
#pragma once
#include <cstdint>
#include <filesystem>

#include "framework/core/tensor.h"
#include "framework/io/mesh/mesh.h"

namespace hf::render {

// float32 [3, size, 2 * size], sRGB-encoded values in [0, 1]. size >= 16.
Tensor head_preview(const io::TriMesh& head, int64_t size = 256);

// head_preview written as an sRGB PNG (atomically, as io::write_image writes).
void write_head_preview(const std::filesystem::path& png, const io::TriMesh& head, int64_t size = 256);

}  // namespace hf::render
