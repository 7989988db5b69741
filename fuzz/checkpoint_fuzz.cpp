// libFuzzer target: the checkpoint loader (HDF5 structure, attributes, tensors, optimiser state, random streams) and
// the hash `info` prints. Input: an HDF5 file. Every outcome must be a checkpoint or an
// hf::Error; anything else is a finding.
#include "framework/core/error.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = hf::fuzz::write_input("c.h5", data, size);
  try {
    const hf::io::Checkpoint ck = hf::io::load_checkpoint(file);
    (void)hf::io::tensors_sha256(ck.model.parameters);
    (void)hf::io::stored_tensors(ck);
  } catch (const hf::Error&) {
  }
  return 0;
}
