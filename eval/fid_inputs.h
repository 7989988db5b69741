// What `eval fid`, `eval kid` and `eval features` read (spec §9.1): pool3 features of a folder of PNG renders,
// feature matrices written by `eval features` (.npy, with a .json sidecar saying which network made them), and
// pytorch-fid's statistics files (.npz with mu and sigma, float64). Each carries its provenance, so that scores
// from random weights are labelled "not comparable to published FID" and features of different networks are
// never compared.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "eval/fid.h"
#include "models/inception/fid_inception.h"

namespace hf::eval {

// How images reach the network: pytorch-fid's resize (clean-fid's "legacy_pytorch" mode).
inline constexpr const char* kFidResizeMode = "bilinear 299x299, align_corners=False, no antialias (legacy_pytorch)";
inline constexpr const char* kNotComparable = "not comparable to published FID";

struct FeatureSource {
  std::string network;      // "fid_inception <params_sha256>", "random-inception seed S", or "unknown (.npz)"
  bool comparable = false;  // made with the real (converted pytorch-fid) weights
};

// The *.png files directly inside `dir`, sorted by file name; none is an error naming the folder.
std::vector<std::filesystem::path> png_files(const std::filesystem::path& dir);

// Pool3 features [N, 2048] float32 of `images` (each read as 8/16-bit PNG values in [0, 1]; grey replicated to
// RGB, alpha dropped, as PIL's convert("RGB")), `batch` images per forward pass. `progress(done, total)` is called
// after each batch when given.
Tensor inception_features(const inception::FidInception& net, const std::vector<std::filesystem::path>& images,
                          int64_t batch = 8, const std::function<void(int64_t, int64_t)>& progress = {});

// Writes features as .npy and the sidecar FILE.json {network, comparable, resize, images, count}.
void write_features(const std::filesystem::path& file, const Tensor& features, const FeatureSource& source,
                    const std::string& images);

// One side of a comparison: features (from a folder or .npy) or only statistics (from .npz).
struct FidInput {
  std::string path;
  std::string kind;  // "images", "features", "statistics"
  FeatureSource source;
  std::optional<Tensor> features;  // [N, D] for images and features
  FeatureStatistics statistics;    // always filled (samples 0 for .npz)
};

// Reads `path`: a folder (features through `net`, which must then be given: the caller says how to get one), an
// .npy feature matrix or an .npz statistics file. Errors name the file or folder.
FidInput read_fid_input(const std::string& path, const inception::LoadedInception* net, int64_t batch,
                        bool need_features);

}  // namespace hf::eval
