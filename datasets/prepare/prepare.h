// `headforge prepare` (issue 5, spec §1): a scan set -> one HDF5 dataset (layout in docs/datasets.md):
// rigidly aligned vertices in cm, maps per resolution (C, A, H, M, S, N, displacement, A_alpha), UV masks, labels,
// split, PCA bases, normalisation statistics, the template and its hash, the attribution.
// The whole set is validated first (validate.h); with any problem nothing is written. The output is written
// through a temporary file renamed over the target (io::write_hdf5_atomically).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "datasets/prepare/validate.h"

namespace hf::data {

struct PrepareOptions {
  std::vector<int64_t> resolutions = {256};  // each one gets /maps/<R>, /masks/<R>, /pca/<R>
  int64_t pca_components = 15;               // K of A (spec §1.2)
  double test_fraction = 0.1;                // when the manifest gives no split (spec §10.22: 90/10 by subject)
  uint64_t seed = 0;                         // of that split
  bool progress = false;                     // lines on stderr
};

// The split when the manifest has none: round(test_fraction * S) test subjects, at least 1 when S >= 2 and
// test_fraction > 0, at most S - 1, drawn by a seeded shuffle (PCG32 stream 5). 0 train, 1 test.
std::vector<uint8_t> seeded_split(int64_t subjects, double test_fraction, uint64_t seed);

// Mean texel edge length (cm) of the template's atlas at res x res: sqrt(surface area / UV area) / res.
double texel_length_cm(const HeadTemplate& t, double cm_per_unit, int64_t res);

// Validates `scans` and writes `out`; on any problem throws hf::Error listing all of them, one per line, and
// writes nothing.
void prepare_dataset(const std::filesystem::path& scans, const std::filesystem::path& out, const PrepareOptions& opt);

}  // namespace hf::data
