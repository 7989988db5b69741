// `headforge synth`: a synthetic biophysical scan set (issue 5; design.md §6). Per subject: labels and a shape
// (identity.h) -> mesh OBJ on the template's topology and UVs; chromophore maps (pigment.h) -> C through the skin
// model's lookup table (sRGB 8-bit PNG), M (16-bit PNG), and the alpha family C_alpha (melanin C_m * alpha,
// nothing else changed; alpha = 1 is the subject's own tone); detail (detail.h) -> displacement (float EXR, cm),
// N (16-bit PNG of (n + 1) / 2) and S (16-bit PNG). Deterministic for a seed: every subject draws from its own
// Generator stream and noise seed, so the result does not depend on the thread count. The folder is built in
// `<out>.tmp-XXXXXX` beside `out` and renamed at the end: a failed run leaves nothing behind.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "datasets/scan_set/scan_set.h"
#include "datasets/template/head_template.h"

namespace hf::data {

// 0.25, 0.5, 0.75, 1, 1.25, 1.5, 2, 2.5, 3.
const std::vector<double>& default_alphas();

struct SynthOptions {
  int64_t subjects = 100;
  int64_t res = 128;                          // maps are res x res, 8 <= res <= 4096
  uint64_t seed = 1;
  std::string template_spec = "builtin";      // builtin | an ICT-FaceKit folder | a scan-set folder (load_template)
  std::vector<double> alphas = default_alphas();  // positive, increasing after sorting; duplicates are an error
  double test_fraction = 0.0;                 // > 0: that share of the subjects (at least one) gets split: test
  std::string name;                           // the scan set's name; default "synthetic-<template name>"
};

// Called after each finished subject (from any thread, one call at a time).
using SynthProgress = std::function<void(int64_t done, int64_t total)>;

// Checks the options (subject count >= 1, resolution range, alphas) and throws hf::Error naming the bad one.
void validate_synth_options(const SynthOptions& options);

// Checks that `out` can be written (it does not exist or is an empty folder, and a folder can be made beside it)
// before any work starts; throws hf::Error naming it.
void check_synth_output(const std::filesystem::path& out);

// Writes the scan set to `out` (which must not exist, or be an empty folder) and returns it as read back from
// the manifest (read_scan_set).
ScanSet synthesize(const SynthOptions& options, const HeadTemplate& tmpl, const std::filesystem::path& out,
                   const SynthProgress& progress = {});

// The file name of a subject's C_alpha map: "C_alpha_0.25.png" (alpha in its shortest exact decimal form).
std::string c_alpha_file_name(double alpha);

}  // namespace hf::data
