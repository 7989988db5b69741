// libFuzzer target: the scan-set manifest reader. Input: the text of manifest.yaml, read from a folder that also holds
// a small valid template (mesh with UVs, parts, masks), so fuzzed manifests reach the subject and template checks.
// Every outcome must be a scan set or a list of problems (hf::Error); anything else is a finding.
#include <string>
#include <vector>

#include "datasets/scan_set/scan_set.h"
#include "framework/core/error.h"
#include "fuzz/fuzz_file.h"
#include "tests/support/tiny_scan_set.h"

// The folder the manifests are read from: a two-subject tiny scan set whose manifest each input replaces.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hf::test::write_tiny_scan_set(hf::fuzz::scratch(), {.subjects = 2});
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  hf::fuzz::write_input("manifest.yaml", data, size);
  try {
    std::vector<std::string> problems;
    (void)hf::data::read_scan_set(hf::fuzz::scratch(), &problems);
  } catch (const hf::Error&) {
  }
  return 0;
}
