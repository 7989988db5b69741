// Scan sets on disk: a folder with manifest.yaml, the template's files and each subject's mesh and maps
// (documented in docs/datasets.md). Written by `synth` and `import`, read by `prepare`.
//
// manifest.yaml:
//   format: headforge-scan-set
//   version: 1
//   name: synthetic-builtin           # free text
//   units: cm                         # vertex units of every mesh
//   synthetic: true                   # results on it are labelled synthetic
//   attribution: "..."                # optional; travels into the HDF5 and everything that shows it
//   template:
//     name: builtin
//     mesh: template/mesh.obj         # with UVs (one atlas, UVs in [0, 1])
//     parts: template/parts.txt       # one part name per line, one line per vertex (part_names())
//     landmarks: {nose_tip: 123, ...}
//     masks: {skin: template/mask_skin.png, lips: ..., eyes: ..., brows: ..., beard: ...}   # 8-bit PNG, 0/255
//     identity_basis: template/identity_basis.npy   # optional, float32 [K, V, 3]
//   classes:                          # label name -> its class names (the index is the label's value)
//     age: [young, adult, old]
//     gender: [female, male]
//     ethnicity: [g1, g2, g3, g4, g5, g6]
//   alphas: [0.25, 0.5, ...]          # optional: the alpha values of the C_alpha family
//   subjects:
//     - id: s0000
//       labels: {age: young, gender: female, ethnicity: g3}
//       split: train                  # optional: train or test
//       mesh: subjects/s0000/mesh.obj
//       maps: {C: subjects/s0000/C.png, S: ..., N: ..., M: ..., displacement: ...}   # M, displacement optional
//       C_alpha: {0.25: subjects/s0000/C_alpha_0.25.png, ...}                       # optional
// Paths are relative to the folder. C and C_alpha are sRGB-encoded; S, N, M and displacement are linear data maps
// (N stores (n + 1) / 2 per channel in a PNG, or n itself in an EXR).
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "datasets/template/head_template.h"

namespace hf::data {

inline constexpr const char* kScanSetFormat = "headforge-scan-set";
inline constexpr int kScanSetVersion = 1;

// Centimetres per mesh unit for the manifest's `units` (cm, mm or m); hf::Error for anything else.
double cm_per_unit(const std::string& units);

// The maps a subject may have; C, S and N are required.
const std::vector<std::string>& map_names();  // C S N M displacement

struct SubjectRecord {
  std::string id;
  std::vector<std::pair<std::string, std::string>> labels;   // label name -> class name, manifest order
  std::string split;                                         // "", "train" or "test"
  std::filesystem::path mesh;                                // relative to the scan-set folder
  std::map<std::string, std::filesystem::path> maps;         // map name -> relative path
  std::vector<std::pair<double, std::filesystem::path>> C_alpha;  // alpha -> relative path, increasing alpha
};

// Where the template's files lie, relative to the scan-set folder (manifest `template:` keys).
struct TemplateFiles {
  std::filesystem::path mesh, parts, identity_basis;         // identity_basis empty when there is none
  std::vector<std::pair<std::string, std::filesystem::path>> masks;  // mask_names() order
};

struct ScanSet {
  std::filesystem::path root;  // the folder
  std::string name;
  std::string units = "cm";
  bool synthetic = false;
  std::string attribution;
  HeadTemplate tmpl;
  TemplateFiles template_files;  // filled by read_scan_set and write_template_files; written by write_manifest
  std::vector<std::pair<std::string, std::vector<std::string>>> classes;  // label -> class names
  std::vector<double> alphas;
  std::vector<SubjectRecord> subjects;

  std::filesystem::path resolve(const std::filesystem::path& relative) const { return root / relative; }
};

// Reads manifest.yaml and the template's files (mesh, parts, masks, basis); subjects' meshes and maps are not read.
// Problems of the manifest itself (missing keys, unknown class names, undeclared or missing labels, duplicate ids,
// bad splits, unknown map names, C_alpha not matching `alphas`, missing template files, a part-label count other
// than the vertex count, unknown part names, masks not square or not of one size) are all collected: with `problems` given they are appended there and reading goes on where it can;
// without it the first one throws hf::Error naming the manifest and the key.
ScanSet read_scan_set(const std::filesystem::path& dir, std::vector<std::string>* problems = nullptr);

// Writes the template's files under dir/template/ (mesh.obj, parts.txt, mask_*.png, identity_basis.npy) and fills
// the manifest's template paths in `set`.
void write_template_files(const std::filesystem::path& dir, ScanSet& set);

// Writes dir/manifest.yaml atomically from `set` (paths as recorded in it).
void write_manifest(const std::filesystem::path& dir, const ScanSet& set);

// NumPy .npy v1/v2 float32 little-endian C-order arrays: what ICT-FaceKit ships and what we store bases in.
Tensor read_npy_f32(const std::filesystem::path& path);
void write_npy_f32(const std::filesystem::path& path, const Tensor& t);

}  // namespace hf::data
