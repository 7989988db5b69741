// The quick pipeline the pipeline, lip-hue and experiment tests share: 8 tiny subjects prepared at 32^2, and
// configs/small/pipeline.yaml trained 2 steps a stage at tiny widths (F, G, the translators, the two SR stages).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace hf::test {

// Every stage two steps at tiny widths; keys without a stage prefix reach each stage that has them.
std::vector<std::string> quick_pipeline_overrides(const std::filesystem::path& data);

// DIR/scans, DIR/data.h5 and the pipeline trained into DIR/pipe (hf::Error when a stage fails or is interrupted).
void make_quick_pipeline(const std::filesystem::path& dir);

}  // namespace hf::test
