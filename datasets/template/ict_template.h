// The ICT-FaceKit head as a HeadTemplate (issue 5, "Template from a folder"; spec §2.2 parts). Source: ICT Face Model
// Light, Li et al., "Learning Formation of Physically-Based Face Attributes", CVPR 2020; github.com/ICT-VGL/ICT-FaceKit
// (MIT, (c) 2020 USC Institute for Creative Technologies). The kept surface, the UV packing and the part rules are
// documented in docs/datasets.md.
#pragma once
#include <cstdint>
#include <filesystem>

#include "datasets/template/head_template.h"

namespace hf::data {

// ICT's face + head-and-neck surface: vertices 0..11247, polygons 0..11143 (quads, triangulated as read_mesh does).
inline constexpr int64_t kIctHeadVertices = 11248;
inline constexpr int64_t kIctHeadPolygons = 11144;
inline constexpr int64_t kIctFaceVertices = 9409;  // vertices 0..9408 are the published "face" region
inline constexpr int64_t kIctFacePolygons = 9230;  // polygons 0..9229 are the face; the rest head and neck

// The MIT notice that travels in HeadTemplate::attribution.
extern const char* const kIctAttribution;

// Reads an ICT-FaceKit folder in either layout:
//   staged:   head_neutral.obj + identity_offsets_head_f32.npy + vertex_indices.json (../shared/data/ict-facekit)
//   upstream: generic_neutral_mesh.obj + identity000.obj ... (as many as present, numbered from 000 without gaps)
//             + vertex_indices.json (ICT-FaceKit's FaceXModel/ folder)
// Both give the same template (the upstream mesh is cut to the same prefix); the identity basis is the .npy
// [100, 11248, 3] or identityNNN - neutral (positions parsed as float64, the difference cast to float32) [K, 11248, 3].
// Masks are rasterised at mask_res x mask_res. Every problem is an hf::Error naming the file and what was expected.
HeadTemplate ict_facekit_template(const std::filesystem::path& dir, int64_t mask_res = 512);

// True when dir holds the files of one of the two layouts.
bool is_ict_facekit_folder(const std::filesystem::path& dir);

}  // namespace hf::data
