// A head folder as one glTF 2.0 binary (.glb) for artists (design §4; issue 14), written with tinygltf:
//   - one mesh, one primitive: POSITION in metres (the head folder's cm x 0.01, as glTF's unit is the metre),
//     NORMAL (the renderer's angle-weighted vertex normals), TEXCOORD_0 (v flipped: glTF's UV origin is the image's
//     top-left), TANGENT (render/tangents.h, with the normal map), uint32 indices; a vertex per distinct
//     (position, UV) corner pair, in order of first use, so UV seams split vertices;
//   - a PBR metallic-roughness material: baseColorTexture C (8-bit sRGB PNG), metallic 0, roughness 0.5,
//     normalTexture N (16-bit PNG, OpenGL convention: glTF's own), and KHR_materials_specular with specularTexture
//     S (the extension reads the strength from the alpha channel: a 16-bit RGBA PNG with S in every channel),
//     specularFactor 1; double-sided (the head is open at the neck);
//   - every image embedded as PNG in the binary buffer; asset.generator "headforge", asset.copyright head.yaml's
//     attribution when there is one.
// Written to a temp file and renamed: a failed export leaves nothing.
#pragma once
#include <filesystem>

namespace hf::render {

void write_head_glb(const std::filesystem::path& head_dir, const std::filesystem::path& glb);

}  // namespace hf::render
