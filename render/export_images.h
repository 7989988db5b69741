// The head's maps encoded as the PNG files an export embeds (glTF) : C as 8-bit sRGB RGB, N as 16-bit RGB (data,
// never sRGB-converted), S as 16-bit RGBA with S in every channel (KHR_materials_specular reads its strength from
// alpha). Read through read_surface_maps, so a missing or wrong-shaped map fails here, naming the file.
#pragma once
#include <string>

#include "render/head_folder.h"

namespace hf::render {

struct ExportImages {
  std::string reflectance_png;  // always present
  std::string normal_png;       // "" when the head has no N
  std::string specular_png;     // "" when the head has no S
};

ExportImages export_images(const HeadFolder& head);

}  // namespace hf::render
