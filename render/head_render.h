// Renders of a head folder (the `render` verb, generate's preview.png): the textured renderer (textured.h) under a
// light preset, from a named view or as a turntable strip, framed from the mesh's bounding box so any template's
// units work. The views assume the template's frame: +y up, the face looking along +z.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "framework/core/tensor.h"
#include "render/head_folder.h"
#include "render/textured.h"

namespace hf::render {

inline constexpr const char* kHeadViews[] = {"front", "three-quarter", "profile", "back"};

struct HeadRenderOptions {
  int64_t width = 512, height = 512;  // of one view
  std::string view = "front";         // one of kHeadViews (ignored by a turntable)
  int64_t turntable = 0;              // > 0: that many views, yaw 360 k / N from the front, side by side in one strip
  std::string light = "studio";       // one of kLightPresets
  int64_t supersample = 2;
};

// The camera yaw of a named view in degrees (front 0, three-quarter -40, profile -90, back 180); an unknown name is
// an error listing them.
float view_yaw(const std::string& view);

// A camera at `yaw_degrees` around the head, framed so the whole head fits any yaw at this aspect ratio.
Camera head_camera(const io::TriMesh& mesh, float yaw_degrees, int64_t width, int64_t height);

// sRGB-encoded float32 [3, height, width] (a turntable: [3, height, N * width]).
Tensor render_head(const io::TriMesh& mesh, const SurfaceMaps& maps, const HeadRenderOptions& options = {});

// Reads the head folder `dir` (open_head_folder, read_surface_maps) and renders it.
Tensor render_head_folder(const std::filesystem::path& dir, const HeadRenderOptions& options = {});

// render_head_folder written as an 8-bit sRGB PNG, atomically (io::write_image).
void write_head_render(const std::filesystem::path& dir, const std::filesystem::path& png,
                       const HeadRenderOptions& options = {});

}  // namespace hf::render
