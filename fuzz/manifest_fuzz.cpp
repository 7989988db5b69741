// libFuzzer target: the scan-set manifest reader. Input: the text of manifest.yaml, read from a folder holding nothing
// else: every key, label, class, split, map and C_alpha check runs, each file is reported missing (reading real
// meshes and images per input would cost 100 times more; those loaders have targets of their own). Every outcome
// must be a scan set or a list of problems (hf::Error); anything else is a finding.
#include <string>
#include <vector>

#include "datasets/scan_set/scan_set.h"
#include "framework/core/error.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hf::fuzz::write_input("manifest.yaml", data, size);
  try {
    std::vector<std::string> problems;
    (void)hf::data::read_scan_set(hf::fuzz::scratch(), &problems);
  } catch (const hf::Error&) {
  }
  return 0;
}
